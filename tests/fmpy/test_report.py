"""The report command's generator (tools/report/report.py) on a short setting: 1 s analysed
after 0.5 s settling, run twice with different pit widths, on the FMI 3.0 archive as
scripts/report.sh runs it. Every figure must exist as a real PNG with content, the HTML must
carry them inline, and the sideband table must be this run's numbers: equal to an independent
fmpy run of the FMI 2.0 archive, and changed by a pit parameter."""

from __future__ import annotations

import json
import os
import struct
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from gearfmu import MESH_HZ, PITTING_LEVELS, SHAFT_HZ, amplitude_spectrum, repo_root

FIGURES = [
    "tvms_levels.png",
    "tvms_sweep_u.png",
    "tvms_sweep_a.png",
    "tvms_sweep_b.png",
    "spectra_full.png",
    "spectra_zoom.png",
    "sidebands_bar.png",
]
SHORT = ["--duration", "1", "--settle", "0.5"]
FS = 51200.0


def generate(out: Path, fmu: Path, *extra: str) -> dict:
    root = repo_root()
    cmd = [sys.executable, str(root / "tools/report/report.py"), "--out", str(out), "--fmu", str(fmu),
           *SHORT, *extra]
    exe = os.environ.get("PGP_TVMS_EXAMPLE")
    if exe:
        cmd += ["--tvms-example", exe]
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=root, timeout=600)
    assert r.returncode == 0, f"{' '.join(cmd)} failed:\n{r.stdout}\n{r.stderr}"
    assert "stage 5/5" in r.stdout and "Summary" in r.stdout, r.stdout
    return json.loads((out / "results.json").read_text())


@pytest.fixture(scope="module")
def runs(fmu3_file, tmp_path_factory):
    a = tmp_path_factory.mktemp("report_default")
    b = tmp_path_factory.mktemp("report_narrow")
    return {"default": (a, generate(a, fmu3_file)), "narrow": (b, generate(b, fmu3_file, "--a", "0.2"))}


def png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{path.name} is not a PNG"
    length, kind = struct.unpack(">I4s", data[8:16])
    assert kind == b"IHDR" and length == 13, f"{path.name}: no IHDR chunk first"
    crc = struct.unpack(">I", data[29:33])[0]
    assert crc == zlib.crc32(data[12:29]), f"{path.name}: IHDR checksum wrong"
    return struct.unpack(">II", data[16:24])


@pytest.mark.parametrize("name", FIGURES)
def test_every_figure_is_a_png_with_content(runs, name):
    out, results = runs["default"]
    path = out / name
    assert path.is_file(), f"{name} missing; wrote {sorted(p.name for p in out.iterdir())}"
    assert name in results["figures"]
    w, h = png_size(path)
    assert w >= 600 and h >= 300, f"{name}: {w}x{h}"
    rgb = Image.open(path).convert("RGB")  # decodes every row: a truncated file fails
    colours = rgb.getcolors(w * h)
    assert len(colours) > 50, f"{name}: only {len(colours)} colours"
    assert max(c for c, _ in colours) < 0.97 * w * h, f"{name}: almost a single colour"
    img = np.asarray(rgb)
    ink = np.any(img < 128, axis=2)  # dark pixels: text, axes, curves
    assert 0.005 < ink.mean() < 0.5, f"{name}: {ink.mean():.4f} of the pixels are dark"


def test_report_md_and_html_show_every_figure(runs):
    out, _ = runs["default"]
    md = (out / "report.md").read_text()
    html = (out / "report.html").read_text()
    for name in FIGURES:
        assert f"]({name})" in md, f"report.md does not show {name}"
    assert html.count('src="data:image/png;base64,') == len(FIGURES)
    assert "<table>" in html


def line(amp: np.ndarray, hz: float) -> float:
    return float(amp[int(round(hz))])  # 1 s analysed: 1 Hz bins


def test_sideband_table_is_the_fmu_run(runs, unzipdir, md):
    """An fmpy run of the FMU made here (severe, same settings) gives the table's numbers."""
    from fmpy import simulate_fmu

    out, results = runs["default"]
    k0, n = round(0.5 * FS), round(1.0 * FS)
    res = simulate_fmu(unzipdir, model_description=md, start_values={"pitting.level": PITTING_LEVELS["severe"]},
                       stop_time=(k0 + n) / FS, output_interval=1 / FS, output=["sensor.a_y"])
    x = np.asarray(res["sensor.a_y"][k0 : k0 + n], dtype=float)
    _, amp = amplitude_spectrum(x - x.mean(), FS)
    assert "(FMI 3.0) run through fmpy" in (out / "report.md").read_text()
    assert results["fmpy"]["severe"]["do_steps"] < 0.01 * (k0 + n)  # in blocks, not per sample
    table = {r["hz"]: r for r in results["sidebands"]}
    assert len(table) == 15
    report_md = (out / "report.md").read_text()
    for hz in (MESH_HZ - SHAFT_HZ, MESH_HZ, MESH_HZ + SHAFT_HZ, 2 * MESH_HZ + 2 * SHAFT_HZ, 3 * MESH_HZ):
        got = table[hz]["severe"]
        assert got == pytest.approx(line(amp, hz), rel=1e-9), hz
        row = next(r for r in report_md.splitlines() if r.startswith(f"| {table[hz]['line']} |"))
        assert f"{got:.3g}" in row or f"{got:.2e}" in row, (hz, row)


def test_table_numbers_change_with_the_pit_width(runs):
    """Narrower pits (a = 0.2 instead of 0.3 mm) take less width off the tooth, so every
    sideband of a pitted level must change and the first sidebands shrink. (The depth is a
    weak lever: the Hertz term sees only the width, the beam terms little of 0.1 mm.)"""
    _, a = runs["default"]
    _, b = runs["narrow"]
    assert a["settings"]["pit_mm"]["a"] == 0.3 and b["settings"]["pit_mm"]["a"] == 0.2
    for ra, rb in zip(a["sidebands"], b["sidebands"]):
        assert ra["hz"] == rb["hz"]
        assert ra["healthy"] == rb["healthy"], f"healthy {ra['line']} changed with the pit width"
        if abs(ra["order"]) == 1:  # (the ±2 lines of slight are partly sampling artefacts)
            for level in ("slight", "moderate", "severe"):
                assert abs(rb[level] / ra[level] - 1) > 1e-3, (level, ra["line"], ra[level], rb[level])
    # narrower pits: less stiffness loss, smaller first sidebands
    assert b["first_sideband_sums"]["severe"] < a["first_sideband_sums"]["severe"]
    assert b["tvms"]["levels"]["severe"]["max_reduction"] < a["tvms"]["levels"]["severe"]["max_reduction"]
