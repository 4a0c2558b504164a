"""Smoke test of the packed FMU in fmpy: both validators, the exports, and a default run.

Run from the repository root (after `cargo run --release -p fmu-build`, which this test also
does itself when the FMU is missing):

    python3 -m venv /tmp/fmu-venv
    /tmp/fmu-venv/bin/pip install fmpy==0.3.32 fmu-manipulation-toolbox==2.0 numpy pytest
    /tmp/fmu-venv/bin/python -m pytest -q tests/fmpy/test_smoke.py

`PITTED_GEAR_PAIR_FMU` overrides the FMU path. The stiffness reference comes from the TVMS
engine itself, through `cargo run --release --example fmu_stiffness_probe`.
"""

import math
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

ROOT = Path(__file__).resolve().parents[2]
FMU = Path(os.environ.get("PITTED_GEAR_PAIR_FMU", ROOT / "target" / "fmu" / "PittedGearPair.fmu"))
F1 = 30.0  # Hz, the paper's pinion speed


@pytest.fixture(scope="module")
def fmu():
    if not FMU.exists():
        subprocess.run(["cargo", "run", "--release", "-p", "fmu-build"], cwd=ROOT, check=True)
    return str(FMU)


def engine_stiffness(angles, level="healthy"):
    """k(theta) from the Rust TVMS engine for each angle (rad)."""
    text = "\n".join(repr(float(a)) for a in angles) + "\n"
    out = subprocess.run(
        ["cargo", "run", "-q", "--release", "--example", "fmu_stiffness_probe", "--", "--level", level],
        cwd=ROOT, input=text, capture_output=True, text=True, check=True,
    ).stdout
    return np.array([float(x) for x in out.split()])


def test_fmpy_validate_finds_no_problems(fmu):
    assert validate_fmu(fmu) == []


def test_fmutool_check_passes(fmu):
    tool = shutil.which("fmutool") or str(Path(sys.executable).with_name("fmutool"))
    result = subprocess.run([tool, "-input", fmu, "-check"], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_binary_exports_exactly_the_34_fmi2_functions(fmu, tmp_path):
    with zipfile.ZipFile(fmu) as z:
        z.extract("binaries/linux64/PittedGearPair.so", tmp_path)
    so = tmp_path / "binaries" / "linux64" / "PittedGearPair.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    fmi2 = [l.split()[-1] for l in nm.stdout.splitlines() if " T fmi2" in l]
    assert len(fmi2) == 34, fmi2


def test_default_run_holds_30_hz_and_reports_the_engine_stiffness(fmu):
    result = simulate_fmu(fmu, stop_time=0.2, output_interval=1.0 / 51200)
    assert len(result) == 10241
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name])), name
    w = result["pinion.w"]
    assert abs(w.mean() / (2 * math.pi * F1) - 1) < 1e-4, w.mean()
    # mesh.stiffness is the engine's k at the reported pinion.phi, to rounding.
    phi, k = result["pinion.phi"], result["mesh.stiffness"]
    reference = engine_stiffness(phi[::16])
    rel = np.abs(k[::16] - reference) / reference
    assert rel.max() <= 1e-12, rel.max()
    # At the end of initialization mesh.stiffness is k(pinion.phi_start = 0).
    assert k[0] == engine_stiffness([0.0])[0]


def test_start_values_in_display_units_and_pitting(fmu):
    result = simulate_fmu(
        fmu,
        stop_time=0.05,
        output_interval=1e-4,
        start_values={"pinion.w_start": (900.0, "rpm"), "pitting.level": 3},
    )
    assert abs(result["pinion.w"][0] - 900 * math.pi / 30) < 1e-9
    phi, k = result["pinion.phi"], result["mesh.stiffness"]
    reference = engine_stiffness(phi, level="severe")
    assert (np.abs(k - reference) / reference).max() <= 1e-12


def test_serialized_state_continues_exactly_in_a_fresh_instance(fmu, tmp_path):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    unzip = extract(fmu, unzipdir=str(tmp_path / "unzipped with space"))
    md = read_model_description(unzip)
    vrs = {v.name: v.valueReference for v in md.modelVariables}
    out = [vrs[n] for n in ("pinion.phi", "pinion.w", "sensor.a_y", "mesh.force")]

    def slave(name):
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        s.instantiate()
        return s

    h = 1e-4
    a = slave("a")
    a.setupExperiment(startTime=0.0)
    a.enterInitializationMode()
    a.exitInitializationMode()
    for i in range(100):
        a.doStep(i * h, h)
    blob = a.serializeFMUstate(a.getFMUstate())
    reference = []
    for i in range(100, 200):
        a.doStep(i * h, h)
        reference.append(a.getReal(out))
    a.terminate()
    a.freeInstance()

    b = slave("b")  # never initialized
    b.setFMUstate(b.deSerializeFMUstate(blob))
    continued = []
    for i in range(100, 200):
        b.doStep(i * h, h)
        continued.append(b.getReal(out))
    b.terminate()
    b.freeInstance()
    assert continued == reference
