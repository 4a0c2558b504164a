"""`simulate_fmu` the way users call it: defaults, start values (with display units), every
pitting level, rejected names and values, input signals and the choice of output interval."""

from __future__ import annotations

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from gearfmu import (
    GEAR_TEETH,
    PINION_TEETH,
    PITTING_LEVELS,
    SHAFT_HZ,
    LogSink,
    real_outputs,
    relative_deviation,
    simulate,
)

H = 1e-4  # communication step of most runs [s]
GEAR_TAU_DEFAULT = -20.0 * GEAR_TEETH / PINION_TEETH


@pytest.fixture(scope="module")
def default_run(unzipdir, md):
    return simulate(unzipdir, md, stop_time=1.0, output_interval=H)


def window(res, t0, t1):
    """Rows with t0 <= t < t1 (on the communication grid)."""
    t = res["time"]
    return (t >= t0 - H / 2) & (t < t1 - H / 2)


def base_radius_pinion(variables) -> float:
    m = float(variables["module"].start)
    z1 = int(variables["pinion.teeth"].start)
    alpha = float(variables["pressure_angle"].start)
    return m * z1 / 2 * math.cos(alpha)


def test_defaults_run_at_a_steady_30_hz(default_run):
    w = default_run["pinion.w"]
    assert np.all(np.isfinite(w))
    # 15 pinion revolutions after the start transient; the mean is exact for periodic motion
    sel = window(default_run, 0.5, 1.0)
    assert np.mean(w[sel]) == pytest.approx(2 * math.pi * SHAFT_HZ, rel=1e-4)
    assert np.mean(default_run["gear.w"][sel]) == pytest.approx(
        2 * math.pi * SHAFT_HZ * PINION_TEETH / GEAR_TEETH, rel=1e-4
    )
    # the speed ripple of a stiff mesh is small: no drift, no runaway
    assert np.max(np.abs(w[sel] / (2 * math.pi * SHAFT_HZ) - 1)) < 1e-2


def test_mean_mesh_force_is_pinion_torque_over_base_radius(default_run, variables):
    rb1 = base_radius_pinion(variables)
    tau = float(variables["pinion.tau"].start)
    sel = window(default_run, 0.5, 1.0)
    assert np.mean(default_run["mesh.force"][sel]) == pytest.approx(tau / rb1, rel=0.01)


def test_every_output_is_finite(default_run, md):
    for name in real_outputs(md):
        assert np.all(np.isfinite(default_run[name])), name


def test_mesh_frequency_dominates_the_stiffness(default_run):
    # one stiffness cycle per tooth pitch: 540 cycles per second at 30 Hz
    sel = window(default_run, 0.5, 1.0)
    k = default_run["mesh.stiffness"][sel]
    spec = np.abs(np.fft.rfft(k - k.mean()))
    freqs = np.fft.rfftfreq(len(k), H)
    assert freqs[np.argmax(spec)] == pytest.approx(540.0, abs=2.0)


@pytest.mark.parametrize("rpm", [1800.0, 1200.0])
def test_start_speed_in_rpm_display_unit(unzipdir, md, rpm):
    res = simulate(
        unzipdir, md, start_values={"pinion.w_start": (rpm, "rpm")}, stop_time=0.3,
        output_interval=H,
    )
    w = rpm * math.pi / 30
    assert res["pinion.w"][0] == pytest.approx(w, rel=1e-9)
    assert res["gear.w"][0] == pytest.approx(w * PINION_TEETH / GEAR_TEETH, rel=1e-9)
    revolution = 60.0 / rpm
    sel = window(res, 0.3 - 4 * revolution, 0.3)
    assert np.mean(res["pinion.w"][sel]) == pytest.approx(w, rel=1e-4)


@pytest.fixture(scope="module")
def runs_per_level(unzipdir, md):
    revolution = 1.0 / SHAFT_HZ
    return {
        level: simulate(
            unzipdir, md, start_values={"pitting.level": value}, stop_time=2 * revolution,
            output_interval=H, output=["pinion.phi", "mesh.stiffness", "pitting.level"],
        )
        for level, value in PITTING_LEVELS.items()
    }


def test_every_pitting_level_is_accepted(runs_per_level):
    for level, res in runs_per_level.items():
        assert np.all(res["pitting.level"] == PITTING_LEVELS[level]), level
        assert np.all(np.isfinite(res["mesh.stiffness"])), level
        assert np.all(res["mesh.stiffness"] > 0), level


def test_deeper_pitting_lowers_the_mean_stiffness(runs_per_level):
    means = [float(np.mean(runs_per_level[level]["mesh.stiffness"])) for level in PITTING_LEVELS]
    assert means[0] > means[1] > means[2] > means[3], means


@pytest.mark.parametrize(
    "start_values, culprit",
    [
        ({"module": -0.0035}, "module"),
        ({"face_width": 0.0}, "face_width"),
        ({"youngs_modulus": -2.06e11}, "youngs_modulus"),
        ({"pitting.level": 3, "pitting.u": 0.05}, "pitting.u"),  # pits above the tooth tip
        ({"pitting.custom": "1.9,2.5,0.3,0.2"}, "pitting.custom"),  # 4 of 5 numbers
    ],
)
def test_a_bad_parameter_fails_initialization_with_the_fmus_message(
    unzipdir, md, variables, start_values, culprit
):
    sink = LogSink()
    with pytest.raises(FMICallException) as err:
        simulate(unzipdir, md, start_values=start_values, stop_time=0.01, output_interval=H,
                 logger=sink, debug_logging=True)
    # A value outside the declared [min, max] may be refused as soon as it is set (still
    # inside simulate_fmu's initialization); any other bad value must fail when initialization
    # ends, where the FMU checks the parameters together.
    v = variables[culprit]
    value = start_values[culprit]
    declared_out_of_range = isinstance(value, float) and (
        (v.min is not None and value < float(v.min))
        or (v.max is not None and value > float(v.max))
    )
    allowed = {"fmi2ExitInitializationMode"}
    if declared_out_of_range:
        allowed |= {"fmi2SetReal", "fmi2SetInteger"}
    assert err.value.function in allowed, str(err.value)
    assert err.value.status == 3
    errors = [r for r in sink.records if r.status >= 3]
    assert any(culprit in r.message for r in errors), sink.text()


def test_a_torque_step_accelerates_at_net_torque_over_inertia(unzipdir, md):
    t_step, t_end, extra = 0.1, 0.4, 10.0
    signal = np.array(
        [(0.0, 20.0, GEAR_TAU_DEFAULT), (t_step, 20.0, GEAR_TAU_DEFAULT),
         (t_step, 20.0 + extra, GEAR_TAU_DEFAULT), (t_end, 20.0 + extra, GEAR_TAU_DEFAULT)],
        dtype=[("time", np.float64), ("pinion.tau", np.float64), ("gear.tau", np.float64)],
    )
    res = simulate(unzipdir, md, input=signal, stop_time=t_end, output_interval=H,
                   output=["pinion.w", "gear.w", "pinion.inertia", "gear.inertia"])
    i1, i2 = float(res["pinion.inertia"][0]), float(res["gear.inertia"][0])
    assert i1 > 0 and i2 > 0
    ratio = PINION_TEETH / GEAR_TEETH
    # rigid mesh: (I1 + I2 ratio^2) dw1/dt = tau1 + ratio tau2
    expected = extra / (i1 + i2 * ratio**2)
    t = res["time"]
    before = window(res, 0.02, t_step)
    after = window(res, t_step + 0.02, t_end)
    slope_before = np.polyfit(t[before], res["pinion.w"][before], 1)[0]
    slope_after = np.polyfit(t[after], res["pinion.w"][after], 1)[0]
    slope_gear = np.polyfit(t[after], res["gear.w"][after], 1)[0]
    assert abs(slope_before) < 0.02 * expected
    assert slope_after == pytest.approx(expected, rel=0.02)
    assert slope_gear == pytest.approx(expected * ratio, rel=0.02)


def test_output_interval_does_not_change_the_solution(unzipdir, md):
    names = real_outputs(md)
    stop = 0.2
    coarse = simulate(unzipdir, md, stop_time=stop, output_interval=1e-4, output=names)
    fine = simulate(unzipdir, md, stop_time=stop, output_interval=1 / 51200, output=names)
    # shared points every 1/400 s: every 25th coarse and every 128th fine sample
    a, b = coarse[::25], fine[::128]
    assert len(a) == len(b) == round(stop * 400) + 1
    np.testing.assert_allclose(a["time"], b["time"], rtol=0, atol=1e-12)
    worst = {name: relative_deviation(b[name], a[name]) for name in names}
    bad = {k: v for k, v in worst.items() if not v <= 1e-7}
    assert not bad, f"relative deviation above 1e-7: {bad}"
