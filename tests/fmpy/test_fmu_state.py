"""FMU state through fmpy, the three patterns of fmpy's own tests: pause and continue; get the
state, terminate, set it, continue; serialize, deserialize into a fresh instance, continue.
Each continuation must equal the uninterrupted run (1e-12 relative)."""

from __future__ import annotations

from contextlib import contextmanager

import numpy as np
import pytest
from fmpy import instantiate_fmu

from gearfmu import real_outputs, relative_deviation, simulate

# A binary-exact grid: every communication point start + n*H is exact in floating point, so the
# interrupted and the uninterrupted run make bit-identical doStep calls and any difference comes
# from the saved state alone (with H = 1e-4 the grids differ in the last bits, which the stiff
# mesh turns into ~1e-12 differences by itself).
H = 2.0**-13  # 122 us
PAUSE = 800 * H  # 0.098 s
STOP = 1600 * H  # 0.195 s
# a non-default scenario, so that a continuation which forgot the parameters would differ
START_VALUES = {"pitting.level": 3, "pinion.w_start": 2 * np.pi * 25, "mesh.damping_ratio": 0.05}


@pytest.fixture(scope="module")
def names(md):
    return real_outputs(md) + ["mesh.pairs_in_contact"]


@pytest.fixture(scope="module")
def uninterrupted(unzipdir, md, names):
    return simulate(unzipdir, md, start_values=START_VALUES, stop_time=STOP, output_interval=H,
                    output=names)


@contextmanager
def paused(unzipdir, md, names):
    """A new instance run until PAUSE and left initialized (not terminated), with the result of
    that first part; freed on exit."""
    fmu = instantiate_fmu(unzipdir, md)
    try:
        yield fmu, simulate(
            unzipdir, md, fmu_instance=fmu, start_values=START_VALUES, stop_time=STOP,
            output_interval=H, output=names, terminate=False,
            step_finished=lambda time, recorder: time < PAUSE - H / 2,
        )
    finally:
        fmu.freeInstance()


def assert_continues(uninterrupted, first, second, names):
    assert first["time"][-1] == pytest.approx(PAUSE, abs=1e-12)
    assert second["time"][0] == pytest.approx(PAUSE, abs=1e-12)
    assert second["time"][-1] == pytest.approx(STOP, abs=1e-12)
    k0 = len(first) - 1
    ref = uninterrupted[k0:]
    assert len(ref) == len(second)
    np.testing.assert_allclose(second["time"], ref["time"], rtol=0, atol=1e-10)
    for name in names:
        assert first[name][-1] == second[name][0], name
        dev = relative_deviation(second[name], ref[name])
        assert dev <= 1e-12, f"{name}: continuation deviates by {dev:.3e} (relative)"


def test_pause_and_continue(unzipdir, md, names, uninterrupted):
    with paused(unzipdir, md, names) as (fmu, first):
        second = simulate(unzipdir, md, fmu_instance=fmu, start_time=PAUSE, stop_time=STOP,
                          output_interval=H, output=names, initialize=False)
    assert_continues(uninterrupted, first, second, names)


def test_get_state_terminate_set_state_continue(unzipdir, md, names, uninterrupted):
    with paused(unzipdir, md, names) as (fmu, first):
        state = fmu.getFMUState()
        fmu.terminate()
        second = simulate(unzipdir, md, fmu_instance=fmu, start_time=PAUSE, stop_time=STOP,
                          output_interval=H, output=names, fmu_state=state)
        fmu.freeFMUState(state)
    assert_continues(uninterrupted, first, second, names)


def test_serialize_deserialize_into_a_fresh_instance(unzipdir, md, names, uninterrupted):
    with paused(unzipdir, md, names) as (fmu, first):
        state = fmu.getFMUState()
        blob = fmu.serializeFMUState(state)
        fmu.freeFMUState(state)
        fmu.terminate()
    assert isinstance(blob, bytes) and len(blob) > 0
    # simulate_fmu instantiates a new, never initialized instance and sets the blob into it
    second = simulate(unzipdir, md, start_time=PAUSE, stop_time=STOP, output_interval=H,
                      output=names, fmu_state=blob)
    assert_continues(uninterrupted, first, second, names)


def test_a_state_can_be_restored_more_than_once(unzipdir, md, names):
    # rollback master: take a state, step, roll back, step again: the same result both times
    with paused(unzipdir, md, names) as (fmu, _):
        state = fmu.getFMUState()
        runs = []
        for _ in range(2):
            fmu.setFMUState(state)
            runs.append(simulate(unzipdir, md, fmu_instance=fmu, start_time=PAUSE,
                                 stop_time=PAUSE + 0.02, output_interval=H, output=names,
                                 initialize=False, terminate=False))
        fmu.freeFMUState(state)
    for name in names:
        np.testing.assert_array_equal(runs[0][name], runs[1][name], err_msg=name)
