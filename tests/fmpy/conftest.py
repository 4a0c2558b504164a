"""Fixtures of the fmpy suite: the packed FMU (target/fmu/PittedGearPair.fmu, or $PGP_FMU),
extracted once per session, and its parsed model description; the FMI 3.0 archive beside it
(target/fmu/PittedGearPair-fmi3.fmu, or $PGP_FMU3).

A missing FMU is an error, not a skip, and any skip is turned into a failure at the end of the
session: this suite exists to be run against the archive users get."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from fmpy import extract, read_model_description

from gearfmu import repo_root

_skipped: list[str] = []


def fmu_path() -> Path:
    return Path(os.environ.get("PGP_FMU", repo_root() / "target/fmu/PittedGearPair.fmu"))


@pytest.fixture(scope="session")
def fmu_file() -> Path:
    path = fmu_path()
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build it with `cargo run --release -p fmu-build`")
    return path


def fmu3_path() -> Path:
    return Path(os.environ.get("PGP_FMU3", fmu_path().with_name("PittedGearPair-fmi3.fmu")))


@pytest.fixture(scope="session")
def fmu3_file() -> Path:
    path = fmu3_path()
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build it with `cargo run --release -p fmu-build`")
    return path


@pytest.fixture(scope="session")
def unzipdir(fmu_file, tmp_path_factory) -> str:
    return extract(str(fmu_file), str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def md(unzipdir):
    return read_model_description(unzipdir, validate=True)


@pytest.fixture(scope="session")
def variables(md) -> dict:
    return {v.name: v for v in md.modelVariables}


def pytest_runtest_logreport(report):
    if report.skipped and not hasattr(report, "wasxfail"):
        _skipped.append(report.nodeid)


def pytest_sessionfinish(session, exitstatus):
    if _skipped and exitstatus == 0:
        session.exitstatus = 1


def pytest_terminal_summary(terminalreporter):
    if _skipped:
        terminalreporter.write_line(
            f"FAILED: {len(_skipped)} test(s) skipped; this suite treats a skip as a failure: "
            + ", ".join(_skipped),
            red=True,
        )
