"""Fixtures of the sweep tests: the packed FMU (target/fmu/PittedGearPair.fmu, or $PGP_FMU) and
the FMI 3.0 archive beside it (PittedGearPair-fmi3.fmu, or $PGP_FMU3), and a runner of the FMI
2.0 archive for the direct single runs the sweeps are compared with.

A missing FMU is an error, not a skip; nothing here skips."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from pittedgear.fmu import extract_fmu
from pittedgear.runner import Runner

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fmu_file() -> Path:
    path = Path(os.environ.get("PGP_FMU", REPO / "target/fmu/PittedGearPair.fmu"))
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build it with `cargo run --release -p fmu-build`")
    return path


@pytest.fixture(scope="session")
def fmu3_file(fmu_file) -> Path:
    path = Path(os.environ.get("PGP_FMU3", fmu_file.with_name("PittedGearPair-fmi3.fmu")))
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build it with `cargo run --release -p fmu-build`")
    return path


@pytest.fixture(scope="session")
def direct(fmu_file, tmp_path_factory):
    """A runner of its own in this process (a fresh instance, never reset): the reference."""
    runner = Runner(extract_fmu(fmu_file, tmp_path_factory.mktemp("fmu")), instance_name="direct")
    yield runner
    runner.close()
