"""The TVMS engine (through the `tvms` example) against the independent scipy reference
(pem_reference.Pair) for profile-shifted, tip-altered, opened pairs and pairs with a dedendum
of their own per gear: the shifted tooth, its root and the operating geometry enter the engine
and the reference separately."""

from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import pytest

import pem_reference as ref

TOLERANCE = 1e-7  # as for the standard pair (test_pem_reference.py)
STEP_DEG = 0.37

CASES = {
    # name: (example options, reference arguments)
    "shifted": (["--x1", "0.3", "--x2", "-0.1"], dict(x1=0.3, x2=-0.1)),
    "shifted, short tips": (["--x1", "0.5", "--x2", "0.2", "--k1", "-0.1", "--k2", "-0.05"],
                            dict(x1=0.5, x2=0.2, k1=-0.1, k2=-0.05)),
    "paper-fitted": (["--geometry", "paper-fitted"], dict(k1=-0.0924, k2=-0.0241)),
    "opened centre distance": (["--x1", "0.2", "--centre-distance", "114.6"],
                               dict(x1=0.2, centre_distance=0.1146)),
    # The root alone: the contact stays, the fillet-foundation term moves.
    "deeper pinion root": (["--hf1", "1.3"], dict(hf1=1.3)),
    "own roots, shifted": (["--x1", "0.3", "--x2", "-0.1", "--hf1", "1.2", "--hf2", "1.45"],
                           dict(x1=0.3, x2=-0.1, hf1=1.2, hf2=1.45)),
}


def example_rows(options: list[str]) -> list[tuple[float, float]]:
    exe = os.environ.get("PGP_TVMS_EXAMPLE")
    if not (exe and Path(exe).is_file()):
        pytest.fail(f"$PGP_TVMS_EXAMPLE = {exe!r} is not the built tvms example (scripts/test.sh)")
    cmd = [exe, "--step-deg", str(STEP_DEG), *options]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"{' '.join(cmd)} failed:\n{r.stderr}"
    return [tuple(map(float, line.split(","))) for line in r.stdout.splitlines()[1:]]


@pytest.mark.parametrize("name", CASES)
def test_shifted_tvms_matches_the_independent_reference(name):
    options, geometry = CASES[name]
    pair = ref.Pair(**geometry)
    rows = example_rows(options)
    assert len(rows) > 900
    worst = max((abs(k / pair.mesh_stiffness(math.radians(deg)) - 1.0), deg) for deg, k in rows)
    # Far from the stiffness without the case's change (the standard pair, or the same pair at
    # the rack's roots when the case sets roots), so that agreement means the engine took it.
    without_roots = {key: v for key, v in geometry.items() if key not in ("hf1", "hf2")}
    base = ref.Pair(**without_roots) if without_roots != geometry else ref.STANDARD
    moved = max(abs(k / base.mesh_stiffness(math.radians(deg)) - 1.0) for deg, k in rows)
    print(f"{name}: eps {pair.EPS:.6f}, largest deviation {worst[0]:.2e} at {worst[1]} deg, "
          f"{moved:.2e} from the pair without the change")
    assert moved > 1e-3, "the case must change the stiffness"
    assert worst[0] < TOLERANCE, f"largest deviation {worst[0]:.3e} at theta = {worst[1]} deg"
