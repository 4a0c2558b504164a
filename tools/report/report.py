"""The report generator behind `bash scripts/report.sh`: reproduces the target paper's figures
and statements with this project's model and writes them, side by side with the paper's, to
out/report/ (report.md, report.html, PNG figures, results.json).

Stages (each prints one progress line):
  1. TVMS figures: the `tvms` example's own `--plot` and `--sweeps` figures.
  2. TVMS numbers: the `report_facts` example (geometry, pit-window edges) and the `tvms`
     example's CSV for the four levels and the u, a, b sweeps; windows and ratios from them.
  3. Spectra: `sensor.a_y` of the packed FMU run in fmpy for the four levels (settling time,
     then the analysed duration at 51.2 kHz), the levels in parallel processes; the FMI 3.0
     archive hands over a block of samples per doStep, the FMI 2.0 one a sample per doStep
     (the same samples bit for bit).
  4. Sideband table and bar chart.
  5. report.md, report.html, results.json; a summary table on stdout.

Every number in the report comes from this run; nothing is typed in except the paper's own
statements (PAPER below), which the report sets beside the model's numbers."""

from __future__ import annotations

import argparse
import base64
import json
import math
import multiprocessing
import os
import re
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

# One spectrum and sideband definition for the fmpy suite, the sweeps and this report: the
# project's package (python/, installed into target/venv by scripts/venv.sh).
from pittedgear import MESH_HZ, PITTING_LEVELS, SHAFT_HZ
from pittedgear.spectra import HARMONICS, amplitude_spectrum, line_amplitude
from pittedgear.spectra import sideband_table as spectra_sideband_table

REPO = Path(__file__).resolve().parents[2]

LEVELS = list(PITTING_LEVELS)  # healthy, slight, moderate, severe
LEVEL_COLORS = {"healthy": "#1b7837", "slight": "#2166ac", "moderate": "#e08214", "severe": "#b2182b"}

# Δk below this fraction of the healthy stiffness counts as "no pitting effect" (the threshold
# of the TVMS engine's tests for the paper's pit-free intervals).
PIT_FREE_THRESHOLD = 1e-3
# The tvms example's CSV step; window edges are resolved to this.
CSV_STEP_DEG = 0.01
# The values of the `tvms` example's sweep figures (examples/tvms.rs, `--sweeps`, preset
# `--sweep-level slight`), so the numbers quoted under each figure belong to its curves.
SWEEP_LEVEL = "slight"
SWEEPS = {
    "u": [1.7, 1.9, 2.1, 2.3],
    "a": [0.1, 0.2, 0.3, 0.4, 0.5],
    "b": [0.1, 0.15, 0.2, 0.25, 0.3],
}
# What a run writes besides report.md, report.html and results.json.
FIGURES = ("tvms_levels.png", "tvms_sweep_u.png", "tvms_sweep_a.png", "tvms_sweep_b.png",
           "spectra_full.png", "spectra_zoom.png", "sidebands_bar.png")
# Sideband orders shown in the table: n·f_m + k·f1 for n in HARMONICS, k in ORDERS (pittedgear.spectra).

# A lower accelerometer cutoff for the alias check of the spectra stage: an alias near 51.2 kHz
# drops with the filter's gain there, ~(f_c)^order, while a line of the gear pair in
# [500, 2000] Hz keeps its amplitude (gain > 0.999 up to 2 kHz).
ALIAS_CHECK_SENSOR = {"sensor.order": 8, "sensor.cutoff": 6000.0}

# The target paper's pits, mm (u, a, b, depth): the report's defaults.
PAPER_PIT = {"u": 1.9, "a": 0.3, "b": 0.2, "depth": 0.4}

# The target paper's statements (its abstract and summary, docs/parameters.md).
PAPER = {
    "pit_free_1": (0.0, 15.64),
    "pit_free_2": (20.05, 31.17),
    "pit_free_point": 17.99,
    "contact_end": 31.17,
    "fs": 51200.0,
    "record_s": 10.0,
}


def progress(msg: str) -> None:
    print(f"[report] {msg}", flush=True)


# ----------------------------------------------------------------------------------------------
# Stage 1 and 2: TVMS


def run(cmd: list[str]) -> str:
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    if r.returncode != 0:
        raise SystemExit(f"report: `{' '.join(map(str, cmd))}` failed:\n{r.stderr}")
    return r.stdout


def pit_args(pit: dict) -> list[str]:
    """The pit options (mm) shared by the tvms and report_facts examples."""
    return [x for k in ("u", "a", "b", "depth") for x in (f"--{k}", repr(pit[k]))]


def tvms_csv(exe: Path, level: str, pit: dict) -> tuple[np.ndarray, np.ndarray]:
    out = run([str(exe), "--level", level, "--step-deg", str(CSV_STEP_DEG), *pit_args(pit)])
    data = np.loadtxt(out.splitlines()[1:], delimiter=",", ndmin=2)
    return data[:, 0], data[:, 1]


def intervals(theta: np.ndarray, mask: np.ndarray) -> list[list[float]]:
    """[first, last] θ of each run of consecutive True samples."""
    runs, start = [], None
    for i, m in enumerate(mask):
        if m and start is None:
            start = i
        if start is not None and (not m or i == len(mask) - 1):
            end = i if m else i - 1
            runs.append([float(theta[start]), float(theta[end])])
            start = None
    return runs


@dataclass
class LevelTvms:
    intervals: list[list[float]]
    max_reduction: float  # max (k_h - k)/k_h over the engagement
    theta_of_max: float
    max_outside: float  # max |Δk|/k_h on [0, θ(u−b)] ∪ [θ(u+3b), end]
    mean_reduction_layer1: float  # mean (k_h - k)/k_h over [θ(u−b), θ(u+b)]
    residual_after: float  # max |Δk|/k_h on [θ(u+3b) + 0.5°, end]: the "nearly overlap" part


def reduction_window(theta, k, k_h, end) -> tuple[np.ndarray, list[list[float]], int]:
    """(k_h − k)/k_h, the intervals of the engagement [0, end] where it exceeds the threshold,
    and the index of its maximum on the engagement."""
    on = theta <= end
    rel = (k_h - k) / k_h
    return rel, intervals(theta[on], rel[on] > PIT_FREE_THRESHOLD), int(np.argmax(np.where(on, rel, -np.inf)))


def level_tvms(theta, k, k_h, facts) -> LevelTvms:
    lo, mid, hi = (facts[f"theta_u_{s}_deg"] for s in ("minus_b", "plus_b", "plus_3b"))
    end = facts["engagement_deg"]
    rel, runs, i_max = reduction_window(theta, k, k_h, end)
    on = theta <= end
    outside = on & ((theta < lo) | (theta > hi))
    layer1 = (theta >= lo) & (theta <= mid)
    after = on & (theta >= hi + 0.5)
    return LevelTvms(
        intervals=runs,
        max_reduction=float(rel[i_max]),
        theta_of_max=float(theta[i_max]),
        max_outside=float(np.max(np.abs(rel[outside]))),
        mean_reduction_layer1=float(np.mean(rel[layer1])),
        residual_after=float(np.max(np.abs(rel[after]))),
    )


def tvms_stage(args, out: Path, pit: dict) -> dict:
    t0 = time.perf_counter()
    progress("stage 1/5: TVMS figures (tvms example --plot, --sweeps)")
    run([str(args.tvms_example), "--level", "healthy", "--step-deg", "1", *pit_args(pit),
         "--plot", str(out / "tvms_levels.png"), "--sweeps", str(out),
         "--sweep-level", SWEEP_LEVEL])
    t1 = time.perf_counter()

    progress("stage 2/5: TVMS numbers (report_facts example, tvms CSV of levels and sweeps)")
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:  # the work is in the subprocesses
        facts_job = pool.submit(run, [str(args.facts_example), *pit_args(pit)])
        level_jobs = {lv: pool.submit(tvms_csv, args.tvms_example, lv, pit) for lv in LEVELS}
        sweep_jobs = {key: [pool.submit(tvms_csv, args.tvms_example, SWEEP_LEVEL, dict(pit, **{key: v}))
                            for v in values] for key, values in SWEEPS.items()}
        facts = json.loads(facts_job.result())
        curves = {lv: job.result() for lv, job in level_jobs.items()}
        sweep_curves = {key: [job.result() for job in jobs] for key, jobs in sweep_jobs.items()}
    theta, k_h = curves["healthy"]
    levels = {lv: level_tvms(theta, curves[lv][1], k_h, facts) for lv in LEVELS[1:]}
    lo, mid = facts["theta_u_minus_b_deg"], facts["theta_u_plus_b_deg"]
    layer1 = (theta >= lo) & (theta <= mid)
    mod_vs_sev = float(np.max(np.abs(curves["moderate"][1] - curves["severe"][1])[layer1] / k_h[layer1]))

    # The healthy TVMS does not depend on the pits, so one healthy curve serves every sweep.
    sweeps = {}
    for key, values in SWEEPS.items():
        rows = []
        for v, (th, kl) in zip(values, sweep_curves[key]):
            rel, runs, i_max = reduction_window(th, kl, k_h, facts["engagement_deg"])
            rows.append({"value_mm": v,
                         "window_start_deg": runs[0][0] if runs else math.nan,
                         "window_end_deg": runs[-1][1] if runs else math.nan,
                         "max_reduction": float(rel[i_max]), "theta_of_max_deg": float(th[i_max])})
        sweeps[key] = rows
    t2 = time.perf_counter()
    return {
        "facts": facts,
        "levels": {lv: vars(levels[lv]) for lv in levels},
        "moderate_vs_severe_layer1": mod_vs_sev,
        "slight_over_moderate_layer1": levels["slight"].mean_reduction_layer1
        / levels["moderate"].mean_reduction_layer1,
        "slight_over_moderate_peak": levels["slight"].max_reduction / levels["moderate"].max_reduction,
        "sweeps": sweeps,
        "seconds": {"figures": t1 - t0, "numbers": t2 - t1},
    }


# ----------------------------------------------------------------------------------------------
# Stage 3: spectra through the FMU in fmpy


def fmu_signal(job) -> tuple[np.ndarray, float, int]:
    """Worker (own process): `sensor.a_y` of one pitting level, the FMU stepped by the package's
    runner for its archive: on the FMI 3.0 archive fmpy's `FMU3Slave` in doSteps of a block of
    samples (`block.sensor.a_y`), on the FMI 2.0 archive its `FMU2Slave` in communication steps
    of 1/fs, the way a user's acquisition script would sample it. Both give the same samples bit
    for bit. Returns the samples after the settling time, the wall time of the run and the
    number of doStep calls."""
    from pittedgear.runner import BlockRunner, Record, runner_for

    unzipdir, start_values, fs, settle, n = job
    record = Record(sample_rate=fs, transient=settle, duration=n / fs)
    with runner_for(unzipdir, instance_name="report") as runner:
        signals, wall = runner.run(start_values, record, ["sensor.a_y"])
        steps = record.skipped + n - 1
        if isinstance(runner, BlockRunner):
            steps = -(-steps // min(runner.block_length, steps))
    return signals["sensor.a_y"], wall, steps


def spectra_stage(args, pit: dict) -> dict:
    from fmpy import extract, read_model_description

    fmu = Path(args.fmu)
    if not fmu.is_file():
        raise SystemExit(
            f"report: the spectra stage needs the packed FMU {fmu}, which does not exist; "
            "build it with `cargo run --release -p fmu-build` (scripts/report.sh does)")
    n = round(args.duration * args.fs)
    t0 = time.perf_counter()
    tmp = tempfile.mkdtemp(prefix="pgp-report-")
    unzipdir = extract(str(fmu), tmp)
    md = read_model_description(unzipdir)
    progress(f"stage 3/5: spectra of sensor.a_y through the FMU (FMI {md.fmiVersion}) in fmpy: 4 levels x "
             f"{args.settle + args.duration:g} s at {args.fs:g} Hz "
             f"({round((args.settle + args.duration) * args.fs)} samples each, "
             + ("in blocks" if md.fmiVersion == "3.0" else "one doStep per sample")
             + f", {args.jobs} processes)")
    sensor = {v.name: (v.start, v.unit or "") for v in md.modelVariables
              if v.name.startswith("sensor.") and v.causality == "parameter"}
    # Pit sizes go to the FMU only where they differ from the report's defaults (the paper's),
    # so a default run uses the FMU's own start values, as a user's script would.
    pit_values = {f"pitting.{k}": pit[k] / 1000 for k in PAPER_PIT if pit[k] != PAPER_PIT[k]}
    jobs = [(unzipdir, {"pitting.level": PITTING_LEVELS[lv], **pit_values}, args.fs, args.settle, n)
            for lv in LEVELS]
    # The alias check: the healthy pair once more, 1 s, behind a lower accelerometer cutoff.
    check_n = round(min(1.0, args.duration) * args.fs)
    jobs.append((unzipdir, {"pitting.level": 0, **ALIAS_CHECK_SENSOR}, args.fs, args.settle, check_n))
    load = [os.getloadavg()[0]]
    with ProcessPoolExecutor(max_workers=args.jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        results = list(pool.map(fmu_signal, jobs))
    load.append(os.getloadavg()[0])
    wall = time.perf_counter() - t0
    check, _, _ = results.pop()
    check_freqs, check_amp = amplitude_spectrum(check - check.mean(), args.fs)
    spectra, per_level = {}, {}
    for lv, (x, seconds, steps) in zip(LEVELS, results):
        if not np.all(np.isfinite(x)):
            raise SystemExit(f"report: non-finite sensor.a_y for {lv}")
        freqs, amp = amplitude_spectrum(x - x.mean(), args.fs)
        spectra[lv] = amp
        per_level[lv] = {"seconds": seconds, "do_steps": steps, "us_per_step": 1e6 * seconds / steps,
                         "us_per_sample": 1e6 * seconds / (round(args.settle * args.fs) + n - 1),
                         "rms": float(np.std(x)), "alias_peak": off_grid_peak(freqs, amp, (500.0, 2000.0))}
    return {"freqs": freqs, "amp": spectra, "per_level": per_level, "seconds": wall, "fmi_version": md.fmiVersion,
            "df": float(freqs[1]), "sensor": sensor, "load_average": load,
            "alias_check": {"sensor": ALIAS_CHECK_SENSOR, "seconds_analysed": check_n / args.fs,
                            **off_grid_peak(check_freqs, check_amp, (500.0, 2000.0))}}


def sideband_table(spec: dict) -> list[dict]:
    return spectra_sideband_table(spec["freqs"], {lv: spec["amp"][lv] for lv in LEVELS}, MESH_HZ, SHAFT_HZ)


def off_grid_peak(freqs: np.ndarray, amp: np.ndarray, band: tuple[float, float]) -> dict:
    """Largest line in `band` off the 30 Hz grid of the pinion's rotation: no mesh harmonic or
    pitting sideband can be there, so such a line is an artefact of sampling (an alias)."""
    grid = np.abs(freqs / SHAFT_HZ - np.round(freqs / SHAFT_HZ)) * SHAFT_HZ < 0.5 * freqs[1]
    sel = (freqs >= band[0]) & (freqs <= band[1]) & ~grid
    i = int(np.flatnonzero(sel)[np.argmax(amp[sel])])
    return {"hz": float(freqs[i]), "amplitude": float(amp[i]),
            "relative_to_f_m": float(amp[i]) / line_amplitude(freqs, amp, MESH_HZ),
            "offset_from_mesh_harmonic_hz": float(freqs[i] % MESH_HZ)}


def first_sideband_sums(table: list[dict]) -> dict:
    return {lv: sum(r[lv] for r in table if abs(r["order"]) == 1) for lv in LEVELS}


# ----------------------------------------------------------------------------------------------
# Stage 4: figures of the spectra


def plt_module():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"font.size": 10, "axes.grid": True, "grid.alpha": 0.3})
    return plt


def draw_spectra(plt, spec: dict, table: list[dict], path: Path, band: tuple[float, float], title: str,
                 harmonics: range):
    freqs = spec["freqs"]
    # a little room past the band's end, so the sidebands of its last harmonic show
    band = (band[0], band[1] + 0.02 * (band[1] - band[0]))
    sel = (freqs >= band[0]) & (freqs <= band[1])
    fig, axes = plt.subplots(len(LEVELS), 1, figsize=(11, 9.5), sharex=True, sharey=True)
    floor = max(min(float(np.min(spec["amp"][lv][sel][spec["amp"][lv][sel] > 0])) for lv in LEVELS), 1e-12)
    top = max(float(np.max(spec["amp"][lv][sel])) for lv in LEVELS)
    for ax, lv in zip(axes, LEVELS):
        amp = spec["amp"][lv]
        ax.semilogy(freqs[sel], np.maximum(amp[sel], floor), color=LEVEL_COLORS[lv], lw=0.6)
        for n in harmonics:
            ax.axvline(n * MESH_HZ, color="0.4", ls=":", lw=0.8)
        for order, marker, label in ((1, "o", "±1·f1 sideband"), (2, "v", "±2·f1 sideband")):
            pts = [(r["hz"], r[lv]) for r in table if abs(r["order"]) == order and band[0] <= r["hz"] <= band[1]]
            pts += [(n * MESH_HZ + s * order * SHAFT_HZ, line_amplitude(freqs, amp, n * MESH_HZ + s * order * SHAFT_HZ))
                    for n in harmonics if n not in HARMONICS for s in (-1, 1)]
            if pts:
                ax.scatter([p[0] for p in pts], [max(p[1], floor) for p in pts], marker=marker, s=22,
                           facecolors="none", edgecolors="k", lw=0.8, label=label, zorder=3)
        mesh = [(n * MESH_HZ, line_amplitude(freqs, amp, n * MESH_HZ)) for n in harmonics]
        ax.scatter([p[0] for p in mesh], [p[1] for p in mesh], marker="s", s=22, color="k",
                   label="n·f_m (f_m = 540 Hz)", zorder=3)
        ax.set_ylim(floor, top * 20)
        ax.set_ylabel("amplitude [m/s²]")
        ax.set_title(lv, loc="left", fontsize=10, fontweight="bold", color=LEVEL_COLORS[lv], pad=3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper right", bbox_to_anchor=(0.99, 0.965), ncol=3, fontsize=9,
               framealpha=0.9)
    axes[-1].set_xlabel("frequency [Hz]")
    axes[-1].set_xlim(*band)
    fig.suptitle(title, fontsize=11, x=0.01, y=0.995, ha="left")
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def draw_sideband_bars(plt, table: list[dict], path: Path):
    fig, axes = plt.subplots(1, len(HARMONICS), figsize=(13, 4.6), sharey=True)
    positive = [r[lv] for r in table for lv in LEVELS if r[lv] > 0]
    floor = min(positive) / 3
    width = 0.2
    for ax, n in zip(axes, HARMONICS):
        rows = [r for r in table if r["harmonic"] == n]
        x = np.arange(len(rows))
        for j, lv in enumerate(LEVELS):
            vals = [max(r[lv], floor) for r in rows]
            ax.bar(x + (j - 1.5) * width, vals, width, color=LEVEL_COLORS[lv], label=lv, bottom=0)
        ax.set_yscale("log")
        ax.set_ylim(floor, 3 * max(r[lv] for r in table for lv in LEVELS))
        ax.set_xticks(x, [f"{r['hz']:.0f}" for r in rows])
        ax.set_xlabel(f"frequency [Hz] around {n}·f_m = {n * MESH_HZ:.0f} Hz")
        ax.set_title(f"{n}·f_m and its ±1, ±2·f1 sidebands", fontsize=10)
    axes[0].set_ylabel("amplitude of sensor.a_y [m/s²]")
    axes[0].legend(fontsize=9)
    fig.suptitle("Mesh harmonics and sidebands vs pitting severity (FMU in fmpy)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


# ----------------------------------------------------------------------------------------------
# Stage 5: report.md, report.html


def fmt(x: float, digits: int = 3) -> str:
    if x == 0 or not math.isfinite(x):
        return str(x)
    return f"{x:.{digits}g}" if 1e-3 <= abs(x) < 1e5 else f"{x:.{digits - 1}e}"


def deg(x: float) -> str:
    return f"{x:.2f}°"


def pct(x: float) -> str:
    return f"{100 * x:.3g} %"


def iv(runs: list[list[float]]) -> str:
    return " ∪ ".join(f"[{deg(a)}, {deg(b)}]" for a, b in runs) or "none"


def increasing(values) -> bool:
    return all(a < b for a, b in zip(values, values[1:]))


def yes_no(ok: bool) -> str:
    return "yes" if ok else "no"


@dataclass
class Statement:
    topic: str
    paper: str
    model: str
    agrees: str
    note: str = ""


def statements(tv: dict, table: list[dict], sums: dict) -> list[Statement]:
    f = tv["facts"]
    lv = tv["levels"]
    lo, mid, hi, end = f["theta_u_minus_b_deg"], f["theta_u_plus_b_deg"], f["theta_u_plus_3b_deg"], f["engagement_deg"]
    affected = lv["severe"]["intervals"]
    sweep = tv["sweeps"]
    u_starts = [r["window_start_deg"] for r in sweep["u"]]
    a_peaks = [r["max_reduction"] for r in sweep["a"]]
    b_extent = [r["window_end_deg"] - r["window_start_deg"] for r in sweep["b"]]
    b_peaks = [r["max_reduction"] for r in sweep["b"]]
    sums_list = [sums[x] for x in LEVELS]
    monotone_lines = sum(1 for r in table if r["order"] != 0 and increasing([r[x] for x in LEVELS]))
    n_sidebands = sum(1 for r in table if r["order"] != 0)
    def sweep_text(key, value) -> str:
        return f"{key} = " + ", ".join(f"{r['value_mm']:g} mm: {value(r)}" for r in sweep[key])

    out = [
        Statement(
            "pit-free intervals",
            "no pitting effect on θ1 ∈ [0°, 15.64°] ∪ [20.05°, 31.17°]",
            f"severe: Δk > {pct(PIT_FREE_THRESHOLD)} of healthy only on {iv(affected)}; pit window edges "
            f"(contact height u−b, u+3b) at {deg(lo)} and {deg(hi)}; max |Δk|/k outside "
            f"[{deg(lo)}, {deg(hi)}]: {pct(max(lv[x]['max_outside'] for x in lv))}",
            "yes, shifted" if max(lv[x]["max_outside"] for x in lv) < PIT_FREE_THRESHOLD else "no",
            f"edges {lo - PAPER['pit_free_1'][1]:+.2f}° and {hi - PAPER['pit_free_2'][0]:+.2f}° from the paper's",
        ),
        Statement(
            "pit-free point",
            "no pitting effect at θ1 = 17.99° (where the two layers touch)",
            f"layers touch at {deg(mid)}; Δk/k there: "
            + ", ".join(f"{x} {pct(f['reduction_at_touch'][x])}" for x in lv),
            "yes, shifted" if max(abs(f["reduction_at_touch"][x]) for x in lv) < PIT_FREE_THRESHOLD else "no",
            f"{mid - PAPER['pit_free_point']:+.2f}° from the paper's",
        ),
        Statement(
            "moderate = severe in the first window",
            "in (15.64°, 17.99°) moderate and severe reduce the TVMS identically",
            f"max |k_moderate − k_severe|/k_healthy on [{deg(lo)}, {deg(mid)}]: {fmt(tv['moderate_vs_severe_layer1'])}",
            yes_no(tv["moderate_vs_severe_layer1"] < 1e-9),
            "both presets have the same 8 pits in layer 1",
        ),
        Statement(
            "slight ≈ half",
            "slight (half the pits) reduces less there, about half",
            f"slight/moderate mean reduction on the first window: {tv['slight_over_moderate_layer1']:.3f}; "
            f"at the peaks: {tv['slight_over_moderate_peak']:.3f}",
            yes_no(0.35 <= tv["slight_over_moderate_layer1"] <= 0.65),
        ),
        Statement(
            "residual after the pits",
            "on [20.05°, 31.17°] the curves nearly overlap",
            f"max |Δk|/k on [{deg(hi + 0.5)}, {deg(end)}]: "
            + ", ".join(f"{x} {pct(lv[x]['residual_after'])}" for x in lv),
            yes_no(max(lv[x]["residual_after"] for x in lv) < PIT_FREE_THRESHOLD),
            "bending/shear/axial still see the pits below the contact point",
        ),
        Statement(
            "contact end",
            "the pitted tooth leaves contact at 31.17°",
            f"{deg(end)} (contact ratio {f['contact_ratio']:.6f})",
            yes_no(abs(end - PAPER["contact_end"]) < 0.05),
            f"standard {f['pressure_angle_deg']:g}° full-depth geometry gives ε = {f['contact_ratio']:.4f}; "
            f"{PAPER['contact_end']}° would need ε = {PAPER['contact_end'] / f['mesh_pitch_deg']:.4f}",
        ),
        Statement(
            "pit location u",
            "moving the pits from the pitch line towards the tip moves the reduction to later θ1",
            "slight, window start for " + sweep_text("u", lambda r: deg(r["window_start_deg"])),
            yes_no(increasing(u_starts)),
        ),
        Statement(
            "major semi-axis a",
            "a longer major axis (wider pit) reduces the TVMS more",
            "slight, peak reduction for " + sweep_text("a", lambda r: pct(r["max_reduction"])),
            yes_no(increasing(a_peaks)),
        ),
        Statement(
            "minor semi-axis b",
            "b does not change the effective width, so it changes the extent of the reduction, not its depth",
            "slight, window width / peak reduction for " + sweep_text(
                "b", lambda r: f"{r['window_end_deg'] - r['window_start_deg']:.2f}° / {pct(r['max_reduction'])}")
            + f"; over the sweep the width changes ×{max(b_extent) / min(b_extent):.2f}, the peak ×{max(b_peaks) / min(b_peaks):.2f}",
            yes_no(max(b_extent) / min(b_extent) > max(b_peaks) / min(b_peaks)),
        ),
        Statement(
            "sidebands grow with severity",
            "the sideband amplitudes around the mesh harmonics grow with the pitting level",
            "sum of the ±1·f1 sidebands of f_m, 2f_m, 3f_m: "
            + ", ".join(f"{x} {fmt(sums[x])} m/s²" for x in LEVELS)
            + f"; {monotone_lines} of {n_sidebands} individual sideband lines rise strictly with the level",
            yes_no(increasing(sums_list)),
        ),
    ]
    return out


def markdown_table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def geometry_sets_section(facts: dict) -> str:
    """The standard geometry beside the paper-fitted calibration (numbers from report_facts)."""
    sets = facts["geometry_sets"]
    names = {"standard": "standard (used)", "paper_fitted": "paper-fitted",
             "fitted_free_module": "fitted, module freed"}
    paper = "15.64° / 17.99° / 20.05°, 31.17°"
    rows = []
    for key, label in names.items():
        g = sets[key]
        rows.append([
            label, f"{g['module_mm']:.4g} mm", f"{g['pinion_addendum']:.4f} / {g['gear_addendum']:.4f}",
            f"{g['contact_ratio']:.4f}",
            " / ".join(f"{x:.2f}°" for x in g["pit_window_deg"]) + f", {g['engagement_deg']:.2f}°",
            f"{g['residual_max_deg']:.3f}° (rms {g['residual_rms_deg']:.3f}°)", g["use"],
        ])
    table = markdown_table(["geometry", "m", "ha1 / ha2 (ha* + k)", "ε",
                            f"pit window, end of contact (paper {paper})", "largest residual", "used for"], rows)
    return f"""### Standard and paper-fitted geometry

Shortened tips explain the paper's angles: fitting the tip alterations k1, k2 by least squares to
its pit-window angles (contact heights 1.7 / 2.1 / 2.5 mm) and its end of contact gives the
**paper-fitted** set (`GearPairParams::paper_fitted`; method in docs/geometry.md). It is a
stated calibration: everything else in this report (figures, TVMS numbers, spectra) and the
FMU's defaults use the **standard** geometry; the paper-fitted tips are FMU parameters
(`pinion.tip_alteration`, `gear.tip_alteration`) for whoever wants the paper's angles.

{table}
"""


def write_report(out: Path, args, pit: dict, tv: dict, spec: dict, table: list[dict], sums: dict,
                 stmts: list[Statement], timings: dict) -> str:
    f = tv["facts"]
    mean = f["mean_stiffness"]
    n_samples = round(args.duration * args.fs)
    spl = spec["per_level"]
    geometry_rows = [
        ["teeth z1 / z2", f"{f['pinion_teeth']:.0f} / {f['gear_teeth']:.0f}", "paper"],
        ["module m", f"{f['module_mm']:g} mm", "reconstructed: puts u = 1.9 mm on the pitch line "
         f"(r_p − r_b = {f['pinion_pitch_radius_mm'] - f['pinion_base_radius_mm']:.4f} mm)"],
        ["pressure angle α0, ha*, c*", f"{f['pressure_angle_deg']:g}°, {f['addendum_coefficient']:g}, "
         f"{f['clearance_coefficient']:g}", "reconstructed (standard)"],
        ["face width L", f"{f['face_width_mm']:g} mm", "placeholder (Table 1 not recovered)"],
        ["E, ν", f"{f['youngs_modulus_pa'] / 1e9:g} GPa, {f['poisson_ratio']:g}", "typical steel"],
        ["bore radii", f"{f['pinion_bore_radius_mm']:g} / {f['gear_bore_radius_mm']:g} mm", "placeholder"],
        ["pits u, a, b, δ", f"{pit['u']:g}, {pit['a']:g}, {pit['b']:g}, {pit['depth']:g} mm", "paper"],
        ["contact ratio ε", f"{f['contact_ratio']:.6f}", "computed"],
        ["mean TVMS healthy / slight / moderate / severe",
         " / ".join(f"{mean[x] / 1e6:.2f}" for x in LEVELS) + " N/µm", "computed"],
    ]
    lines_hdr = ["line", "Hz"] + LEVELS + ["severe / slight"]
    line_rows = []
    for r in table:
        ratio = r["severe"] / r["slight"] if r["slight"] > 0 else math.inf
        line_rows.append([r["line"], f"{r['hz']:.0f}"] + [fmt(r[x]) for x in LEVELS] + [fmt(ratio)])
    line_rows.append(["Σ ±1·f1 sidebands", "—"] + [fmt(sums[x]) for x in LEVELS]
                     + [fmt(sums["severe"] / sums["slight"])])
    stmt_rows = [[s.topic, s.paper, s.model, s.agrees + (f" ({s.note})" if s.note else "")] for s in stmts]
    time_rows = [[k, f"{v:.1f} s"] for k, v in timings.items()]
    presets = ", ".join(f"{x} = {a} + {b}" for x, (a, b) in f["pits_per_layer"].items())
    peaks = [spl[x]["alias_peak"] for x in LEVELS]
    rel = [p["relative_to_f_m"] for p in peaks]
    rel_range = sorted({pct(p["relative_to_f_m"]) for p in peaks})
    alias_text = (" and ".join(sorted({f"{p['hz']:g} Hz" for p in peaks})) + " with "
                  + " to ".join([rel_range[0], rel_range[-1]] if len(rel_range) > 1 else rel_range)
                  + " of the f_m line (offset "
                  + " and ".join(sorted({f"{p['offset_from_mesh_harmonic_hz']:g} Hz" for p in peaks}))
                  + " from a mesh harmonic)")
    ac = spec["alias_check"]
    check_text = (", ".join(f"`{k}` = {v:g}" for k, v in ac["sensor"].items())
                  + f" (healthy, {ac['seconds_analysed']:g} s analysed) brings it down to {fmt(ac['amplitude'])} m/s² "
                  f"at {ac['hz']:g} Hz, {pct(ac['relative_to_f_m'])} of the f_m line")
    healthy_2 = max(r["healthy"] / next(q["healthy"] for q in table if q["harmonic"] == r["harmonic"] and q["order"] == 0)
                    for r in table if abs(r["order"]) == 2)
    k_60 = next(k for k in range(1, 1000)
                if round((k * args.fs) % MESH_HZ, 6) in (2 * SHAFT_HZ, MESH_HZ - 2 * SHAFT_HZ))
    check_text = (", ".join(f"`{k}` = {v:g}" for k, v in ac["sensor"].items())
                  + f" (healthy, {ac['seconds_analysed']:g} s analysed) brings it down to {fmt(ac['amplitude'])} m/s² "
                  f"at {ac['hz']:g} Hz, {pct(ac['relative_to_f_m'])} of the f_m line")
    sensor_text = ", ".join(f"`{k}` = {v[0]} {v[1]}".strip() for k, v in spec["sensor"].items()) or "no sensor parameters found"
    speed = ", ".join(f"{x} {spl[x]['us_per_sample']:.2f} µs ({spl[x]['do_steps']} doStep calls)" for x in LEVELS)

    md = f"""# PittedGearPair: the target paper reproduced

This report was written by `bash scripts/report.sh` (generator `tools/report/report.py`); every
number below comes from this run. The spectra were computed from the packed FMU
`{Path(args.fmu).name}` (FMI {spec['fmi_version']}) run through fmpy, like a user's script would.

## The model and its parameters

The target paper's Table 1 has not been recovered. The defaults are this project's
**reconstruction** (docs/parameters.md): the values the paper states (teeth, pits, input speed,
sampling) are used as stated, the module is inferred and the rest are placeholders.

{markdown_table(["parameter", "value", "provenance"], geometry_rows)}

## The paper's statements beside the model

Angles are pinion angles θ1 from the pitted tooth's entry into contact. "No effect" means
|Δk| < {pct(PIT_FREE_THRESHOLD)} of the healthy TVMS (sampled every {CSV_STEP_DEG}°).

{markdown_table(["topic", "paper", "model (this run)", "agrees?"], stmt_rows)}

### Where the model differs, and why

- **Reconstructed Table 1.** Face width, bores, masses, bearings, damping and torque are
  placeholders: absolute stiffness and vibration amplitudes are not comparable with the paper,
  only trends, angles and ratios are.
- **Contact end {deg(f['engagement_deg'])} vs 31.17°.** A standard {f['pinion_teeth']:.0f}/{f['gear_teeth']:.0f}, {f['pressure_angle_deg']:g}°, ha* = {f['addendum_coefficient']:g} pair has
  ε = {f['contact_ratio']:.5f}, i.e. one tooth is in contact for ε·360°/z1 =
  {deg(f['engagement_deg'])}. The paper's 31.17° would need ε = {PAPER['contact_end'] / f['mesh_pitch_deg']:.4f}, which standard geometry
  does not give (a shortened effective tip, tip relief or a different pressure angle could; the
  paper does not say). The model keeps the standard geometry; the shortened-tip calibration
  is set beside it below.
- **Pit window edges {lo_hi(f)} vs the paper's 15.64° / 17.99° / 20.05°.** The model's edges are the
  angles where the contact height on the pitted tooth equals u − b, u + b and u + 3b; they lie
  {f['theta_u_minus_b_deg'] - PAPER['pit_free_1'][1]:+.2f}°, {f['theta_u_plus_b_deg'] - PAPER['pit_free_point']:+.2f}° and
  {f['theta_u_plus_3b_deg'] - PAPER['pit_free_2'][0]:+.2f}° from the paper's. A least-squares fit of the paper's three
  angles needs a start of contact about 0.5° later than the standard one (docs/parameters.md),
  the same kind of shift as the unexplained 31.17°.
- **Severity presets.** The paper gives no pit counts; {presets} (pits in layer 1 + layer 2,
  evenly spaced across the face) is this project's reading of "slight has half the pits" of
  moderate in the first window and "severe has more" beyond it.

{geometry_sets_section(f)}
## Time-varying mesh stiffness

![TVMS of the four levels](tvms_levels.png)

*`tvms_levels.png`: TVMS over the pitted tooth's engagement [0°, {deg(f['engagement_deg'])}] and the Δk
panel (the `tvms` example's `--plot`).* Largest reduction: """ + ", ".join(
        f"{x} {pct(tv['levels'][x]['max_reduction'])} at {deg(tv['levels'][x]['theta_of_max'])}"
        for x in tv["levels"]) + f""".

### Sensitivity studies ({SWEEP_LEVEL} pitting, the other pit sizes at their defaults)

![u sweep](tvms_sweep_u.png)

*`tvms_sweep_u.png`: pit location u.*

![a sweep](tvms_sweep_a.png)

*`tvms_sweep_a.png`: major semi-axis a (across the face width).*

![b sweep](tvms_sweep_b.png)

*`tvms_sweep_b.png`: minor semi-axis b (along the tooth height).*

{markdown_table(["sweep", "value", "window (Δk > " + pct(PIT_FREE_THRESHOLD) + ")", "peak reduction", "at θ1"],
                [[k, f"{r['value_mm']:g} mm", f"[{deg(r['window_start_deg'])}, {deg(r['window_end_deg'])}]",
                  pct(r["max_reduction"]), deg(r["theta_of_max_deg"])] for k, rows in tv["sweeps"].items() for r in rows])}

## Vibration spectra (FMU in fmpy)

`sensor.a_y` (the pinion's vertical acceleration behind the FMU's anti-aliasing filter) at
{SHAFT_HZ:g} Hz input (f_m = {MESH_HZ:g} Hz), sampled at {args.fs:g} Hz: the first {args.settle:g} s
are discarded (start transient), the next {args.duration:g} s ({n_samples} samples,
{args.duration * SHAFT_HZ:g} pinion revolutions, Δf = {spec['df']:g} Hz) are transformed
(mean removed, no window: the record holds whole revolutions, so every line n·f_m ± k·f1 falls on a
bin). Single-sided amplitude 2|X|/N. The paper's experiment recorded {PAPER['record_s']:g} s at
{PAPER['fs']:g} Hz.

![full spectra](spectra_full.png)

*`spectra_full.png`: 0 to 10·f_m.*

![zoom](spectra_zoom.png)

*`spectra_zoom.png`: [500, 2000] Hz, the paper's experimental band.*

**Lines off the 30 Hz grid are aliases.** No mesh harmonic or pitting sideband of the pinion can
lie off the grid of multiples of {SHAFT_HZ:g} Hz. Over the four levels, the largest such line in
[500, 2000] Hz is at {alias_text}. These are mesh harmonics above the Nyquist frequency folded back by the
sampling: {args.fs:g} Hz mod {MESH_HZ:g} Hz = {args.fs % MESH_HZ:g} Hz, so harmonics near multiples
of the sampling rate land at n·f_m ± {args.fs % MESH_HZ:g} Hz and n·f_m ± {MESH_HZ - args.fs % MESH_HZ:g} Hz
(and their multiples), which is where they are. The FMU's accelerometer filter ({sensor_text})
attenuates them but not completely, because the pinion's acceleration has far more energy in the
high mesh harmonics (near the highest natural frequency) than at f_m. They cannot fall on the
30 Hz grid ({args.fs:g} mod {SHAFT_HZ:g} = {args.fs % SHAFT_HZ:g} Hz), so the ±1·f1 sidebands of the table below
are not affected. The ±2·f1 lines of the healthy pair (at most {pct(healthy_2)} of their mesh line) are
such residues: {k_60} × {args.fs:g} Hz lies {2 * SHAFT_HZ:g} Hz from a multiple of f_m, so harmonics near
it fold onto n·f_m ± {2 * SHAFT_HZ:g} Hz, attenuated by the filter at ~{k_60 * args.fs / 1000:g} kHz. The check run
with a lower filter cutoff, {check_text}: the lines are aliases, and a user who needs a clean
spectrum sets the filter accordingly.

![sidebands](sidebands_bar.png)

*`sidebands_bar.png`: the table below as bars (log scale).*

Amplitudes of `sensor.a_y` [m/s²]:

{markdown_table(lines_hdr, line_rows)}

## Run

{markdown_table(["stage", "wall time"], time_rows)}

Cost per sample of `sensor.a_y` through fmpy (initialization, doStep and reading the samples
{"in blocks" if spec['fmi_version'] == "3.0" else "one doStep per sample"}, divided by the samples simulated):
{speed}; {args.jobs} processes in parallel on {os.cpu_count()} cores; 1-minute load average
{spec['load_average'][0]:.1f} before and {spec['load_average'][1]:.1f} after the spectra stage
(other work on the machine slows this stage in proportion). Total: {sum(timings.values()):.1f} s.
"""
    (out / "report.md").write_text(md)
    return md


def lo_hi(f: dict) -> str:
    return " / ".join(deg(f[f"theta_u_{s}_deg"]) for s in ("minus_b", "plus_b", "plus_3b"))


def write_html(out: Path, md: str) -> None:
    import markdown

    body = markdown.markdown(md, extensions=["tables"])

    def inline(m: re.Match) -> str:
        data = base64.b64encode((out / m.group(1)).read_bytes()).decode("ascii")
        return f'src="data:image/png;base64,{data}"'

    body = re.sub(r'src="([^"]+\.png)"', inline, body)
    html = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>PittedGearPair report</title>
<style>
body {{ font-family: sans-serif; max-width: 1200px; margin: 2em auto; padding: 0 1em; line-height: 1.4; }}
table {{ border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }}
th, td {{ border: 1px solid #bbb; padding: 0.3em 0.6em; vertical-align: top; }}
th {{ background: #eee; }}
img {{ max-width: 100%; }}
</style></head><body>
{body}
</body></html>
"""
    (out / "report.html").write_text(html)


# ----------------------------------------------------------------------------------------------


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=REPO / "out" / "report")
    p.add_argument("--fmu", type=Path, default=REPO / "target" / "fmu" / "PittedGearPair-fmi3.fmu",
                   help="the FMI 3.0 archive (sample blocks, the fast path) or the FMI 2.0 one")
    p.add_argument("--tvms-example", type=Path, default=REPO / "target" / "release" / "examples" / "tvms")
    p.add_argument("--facts-example", type=Path,
                   default=REPO / "target" / "release" / "examples" / "report_facts")
    p.add_argument("--duration", type=float, default=PAPER["record_s"], help="analysed seconds")
    p.add_argument("--settle", type=float, default=0.5, help="discarded start transient, s")
    p.add_argument("--fs", type=float, default=PAPER["fs"], help="sampling rate, Hz")
    p.add_argument("--jobs", type=int, default=2, help="parallel fmpy processes")
    for k, v in PAPER_PIT.items():
        p.add_argument(f"--{k}", type=float, default=v, help=f"pit {k}, mm (TVMS and FMU)")
    args = p.parse_args(argv)
    for exe in (args.tvms_example, args.facts_example):
        if not exe.is_file():
            raise SystemExit(f"report: {exe} does not exist (cargo build --release --examples)")
    revolutions = args.duration * SHAFT_HZ
    if abs(revolutions - round(revolutions)) > 1e-9 or args.duration <= 0:
        raise SystemExit(f"report: --duration must hold whole pinion revolutions (k/30 s), got {args.duration}")
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    # No figure or report of an earlier run may pass for this one's.
    for old in (out / n for n in (*FIGURES, "report.md", "report.html", "results.json")):
        old.unlink(missing_ok=True)
    pit = {"u": args.u, "a": args.a, "b": args.b, "depth": args.depth}

    t_start = time.perf_counter()
    tv = tvms_stage(args, out, pit)
    spec = spectra_stage(args, pit)
    t = time.perf_counter()
    progress("stage 4/5: sideband table and spectrum figures")
    table = sideband_table(spec)
    sums = first_sideband_sums(table)
    plt = plt_module()
    draw_spectra(plt, spec, table, out / "spectra_full.png", (0.0, 10 * MESH_HZ),
                 f"Amplitude spectra of sensor.a_y, 0–10·f_m ({args.duration:g} s at {args.fs:g} Hz, FMU in fmpy)",
                 range(1, 11))
    draw_spectra(plt, spec, table, out / "spectra_zoom.png", (500.0, 2000.0),
                 f"Amplitude spectra of sensor.a_y, [500, 2000] Hz ({args.duration:g} s at {args.fs:g} Hz, FMU in fmpy)",
                 range(1, 4))
    draw_sideband_bars(plt, table, out / "sidebands_bar.png")
    t_fig = time.perf_counter() - t

    missing = [name for name in FIGURES if not (out / name).is_file()]
    if missing:
        raise SystemExit(f"report: figures not written: {', '.join(missing)}")

    progress("stage 5/5: report.md, report.html, results.json")
    stmts = statements(tv, table, sums)
    timings = {"TVMS figures": tv["seconds"]["figures"], "TVMS numbers": tv["seconds"]["numbers"],
               "spectra (fmpy)": spec["seconds"], "spectrum figures": t_fig}
    md = write_report(out, args, pit, tv, spec, table, sums, stmts, timings)
    write_html(out, md)
    results = {
        "settings": {"duration_s": args.duration, "settle_s": args.settle, "fs_hz": args.fs, "pit_mm": pit},
        "tvms": {k: v for k, v in tv.items() if k != "seconds"},
        "sidebands": table,
        "first_sideband_sums": sums,
        "fmpy": spec["per_level"],
        "statements": [vars(s) for s in stmts],
        "timings_s": timings,
        "figures": [name for name in FIGURES if (out / name).is_file()],
    }
    (out / "results.json").write_text(json.dumps(results, indent=1))
    total = time.perf_counter() - t_start

    print("\nSummary (paper vs model):")
    width = max(len(s.topic) for s in stmts)
    for s in stmts:
        print(f"  {s.topic:<{width}}  {s.agrees:<13} {s.model[:110]}")
    print("\nSideband amplitudes of sensor.a_y [m/s²]:")
    print("  " + f"{'line':<14}{'Hz':>6}" + "".join(f"{x:>11}" for x in LEVELS))
    for r in table:
        print("  " + f"{r['line']:<14}{r['hz']:>6.0f}" + "".join(f"{fmt(r[x]):>11}" for x in LEVELS))
    print(f"\nwrote {out}/report.md, report.html, results.json and {len(results['figures'])} figures "
          f"in {total:.1f} s: " + ", ".join(results["figures"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
