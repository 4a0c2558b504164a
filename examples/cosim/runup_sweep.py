"""Run-up sweep: the drive ramps the pitted gear pair from rest to 150 Hz at the pinion
(mesh frequency up to 2.7 kHz, its second harmonic to 5.4 kHz) while sensor.a_y is recorded;
writes a spectrogram with the mesh order and its sidebands drawn in, and an order map
(amplitude over pinion order and speed).

    cargo run --release -p drivetrain-ssp
    python examples/cosim/runup_sweep.py [--out target/cosim] [--level 3] [--top-hz 150]

For the sweep the drive and the load differ from the 30 Hz defaults: motor.k = 0.15 N.m/A
(so the EMF at 150 Hz, 141 V, stays below the 200 V limit) and a load without the quadratic
term (c2 = 0: 46 N.m at the gear at 150 Hz instead of ~900 N.m).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import drivetrain as dt  # noqa: E402

FS = 25600.0  # communication rate: Nyquist 12.8 kHz, above the accelerometer's 10 kHz cutoff
Z1 = 18


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=dt.repo_root() / "target" / "cosim")
    ap.add_argument("--level", type=int, default=3, help="pitting.level (0 healthy .. 3 severe)")
    ap.add_argument("--top-hz", type=float, default=150.0, help="final pinion speed [Hz]")
    ap.add_argument("--ramp-s", type=float, default=1.5, help="ramp duration [s]")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    files = dt.FmuFiles.extract()

    w_top = 2 * math.pi * args.top_hz
    params = dt.merge(
        dt.start_from_rest(level=args.level),
        {
            dt.MOTOR: {"motor.k": 0.15, "controller.w_set": w_top, "controller.ramp_rate": w_top / args.ramp_s},
            dt.LOAD: {"c2": 0.0},
        },
    )
    t_end = args.ramp_s + 0.1
    with dt.Drivetrain(files, params) as d:
        r = d.run(t_end, 1 / FS, "gauss-seidel", {dt.GEAR_PAIR: ["pinion.w", "sensor.a_y"], dt.MOTOR: ["tau", "armature.u"]})
    t, x = r["time"], r["gearpair.sensor.a_y"]
    f_pinion = r["gearpair.pinion.w"] / (2 * math.pi)
    print(f"sweep to {f_pinion[-1]:.2f} Hz in {t_end:.2f} s; peak motor torque {r['motor.tau'].max():.1f} N.m, "
          f"peak voltage {r['motor.armature.u'].max():.0f} V")

    # Short-time spectra: 2048 samples (80 ms, 12.5 Hz bins), hop 256.
    n, hop = 2048, 256
    win = np.hanning(n)
    starts = np.arange(0, len(x) - n, hop)
    frames = np.array([np.abs(np.fft.rfft((x[s:s + n] - x[s:s + n].mean()) * win)) * 2 / win.sum() for s in starts])
    freqs = np.fft.rfftfreq(n, 1 / FS)
    t_mid = t[starts + n // 2]
    fp_mid = np.array([f_pinion[s:s + n].mean() for s in starts])
    db = 20 * np.log10(frames + 1e-12)

    fig, ax = plt.subplots(figsize=(9, 5))
    vmax = db.max()
    ax.pcolormesh(t_mid, freqs, db.T, shading="auto", vmin=vmax - 80, vmax=vmax, cmap="magma")
    for order, style in ((Z1, "-"), (Z1 - 1, ":"), (Z1 + 1, ":"), (2 * Z1, "-")):
        ax.plot(t_mid, order * fp_mid, style, color="c", lw=0.7)
    ax.set_ylim(0, 8000)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title(f"sensor.a_y during the run-up (pitting.level {args.level}); lines: orders 18, 18±1, 36")
    fig.tight_layout()
    fig.savefig(args.out / "runup_spectrogram.png", dpi=120)

    # Order map: each frame's spectrum resampled on pinion orders 0..45 (frames of the ramp
    # above 5 Hz, where the mean speed rises monotonically).
    ok = (fp_mid > 5.0) & (t_mid < args.ramp_s) & (np.diff(fp_mid, prepend=0.0) > 0)
    orders = np.linspace(0, 45, 901)
    omap = np.array([np.interp(orders * fp, freqs, row) for fp, row in zip(fp_mid[ok], frames[ok])])
    fig, ax = plt.subplots(figsize=(9, 5))
    odb = 20 * np.log10(omap + 1e-12)
    ax.pcolormesh(orders, fp_mid[ok] * 60, odb, shading="auto", vmin=odb.max() - 80, vmax=odb.max(), cmap="magma")
    for o in (Z1 - 1, Z1, Z1 + 1, 2 * Z1):
        ax.axvline(o, color="c", lw=0.4, ls=":")
    ax.set_xlabel("pinion order")
    ax.set_ylabel("pinion speed [rpm]")
    ax.set_title("Order map of sensor.a_y: mesh order 18 (and 36) with ±1 sidebands through resonance")
    fig.tight_layout()
    fig.savefig(args.out / "runup_orders.png", dpi=120)

    # Where the mesh order responds most: resonance passage.
    mesh_amp = np.array([row[np.argmin(np.abs(freqs - Z1 * fp))] for fp, row in zip(fp_mid, frames)])
    k = int(np.argmax(mesh_amp))
    print(f"largest mesh-order response {mesh_amp[k]:.3g} m/s^2 at pinion {fp_mid[k]:.1f} Hz "
          f"(mesh {Z1 * fp_mid[k]:.0f} Hz); plots in {args.out}")


if __name__ == "__main__":
    main()
