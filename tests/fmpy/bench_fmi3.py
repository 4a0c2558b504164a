"""Benchmark (not a test): 10 s of the severe scenario (pitting.level = 3) sampled at 51.2 kHz.

1. Through fmpy's simulate_fmu, side by side: the FMI 2.0 archive stepped once per sample and the
   FMI 3.0 archive stepped once per block of 512 samples; median wall time of each over
   --repeat runs, their ratio, and a check that both give the same sensor.a_y signal.
2. `--breakdown`: where the time of the FMI 3.0 path goes, as CPU time of this process (median
   over --repeat runs, each after initialization): the FMU's own doStep through raw ctypes
   calls (no fmpy), the bare fmpy `FMU3Slave` loop (doStep + getFloat64 of
   `block.sensor.a_y`, as a user's script writes it) and the package's BlockRunner (samples read
   into numpy), each at several `block.length`s, and fmpy's cost per call. Compare with
   `cargo run --release --example bench_dynamics -- --runs 3 --only 0` (the core, same
   scenario, outputs read at every sample) run in the same session.

    target/venv/bin/python tests/fmpy/bench_fmi3.py [--stop-time 10] [--repeat 3] [--breakdown]
"""

from __future__ import annotations

import argparse
import ctypes
import os
import statistics
import time
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave

ROOT = Path(__file__).resolve().parents[2]
FS = 51200.0


def fmi2_signal(fmu: Path, stop: float) -> np.ndarray:
    r = simulate_fmu(str(fmu), stop_time=stop, output_interval=1 / FS,
                     start_values={"pitting.level": 3}, output=["sensor.a_y"])
    return r["sensor.a_y"][1:]


def fmi3_signal(fmu: Path, stop: float) -> np.ndarray:
    r = simulate_fmu(str(fmu), stop_time=stop, output_interval=512 / FS,
                     start_values={"pitting.level": 3}, output=["block.sensor.a_y", "block.count"])
    blocks, counts = r["block.sensor.a_y"][1:], r["block.count"][1:]
    return np.concatenate([b[:n] for b, n in zip(blocks, counts)])


def simulate_both(a) -> None:
    times: dict[str, list[float]] = {"fmi2": [], "fmi3": []}
    signals = {}
    for _ in range(a.repeat):
        for name, run, fmu in (("fmi2", fmi2_signal, a.fmu2), ("fmi3", fmi3_signal, a.fmu3)):
            t0 = time.perf_counter()
            signals[name] = run(fmu, a.stop_time)
            times[name].append(time.perf_counter() - t0)
    m2, m3 = statistics.median(times["fmi2"]), statistics.median(times["fmi3"])
    same = signals["fmi2"].shape == signals["fmi3"].shape and np.array_equal(
        signals["fmi2"].view(np.uint64), signals["fmi3"].view(np.uint64))
    print(f"{a.stop_time} s at {FS:.0f} Hz, pitting.level 3, {len(signals['fmi3'])} samples, "
          f"median of {a.repeat}")
    print(f"FMI 2.0 per sample : {m2:.3f} s  (runs {', '.join(f'{t:.3f}' for t in times['fmi2'])})")
    print(f"FMI 3.0 blocks     : {m3:.3f} s  (runs {', '.join(f'{t:.3f}' for t in times['fmi3'])})")
    print(f"ratio FMI 3.0 / FMI 2.0: {m3 / m2:.3f}; signals bit-identical: {same}")


class Instance:
    """One FMU3Slave of the FMI 3.0 archive with `block.length` = n, initialized, severe."""

    def __init__(self, unzipdir, md, n: int):
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=f"bench{n}")
        self.fmu.instantiate()
        self.fmu.enterConfigurationMode()
        self.fmu.setUInt64([self.vr["block.length"]], [n])
        self.fmu.exitConfigurationMode()
        self.fmu.setInt32([self.vr["pitting.level"]], [3])
        self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        self.n = n

    def free(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def raw_ctypes_loop(inst: Instance, blocks: int) -> np.ndarray:
    """The FMU's own cost: fmi3DoStep and fmi3GetFloat64 as bare ctypes calls into numpy."""
    f = inst.fmu._functions
    do_step, get = f["fmi3DoStep"], f["fmi3GetFloat64"]
    c = inst.fmu.component
    flags = [ctypes.c_bool() for _ in range(3)]
    last = ctypes.c_double()
    out = (*map(ctypes.byref, flags), ctypes.byref(last))
    vr = (ctypes.c_uint * 1)(inst.vr["block.sensor.a_y"])
    x = np.empty(blocks * inst.n)
    p = ctypes.POINTER(ctypes.c_double)
    h = inst.n / FS
    for b in range(blocks):
        do_step(c, b * h, h, True, *out)
        get(c, vr, 1, x[b * inst.n:].ctypes.data_as(p), inst.n)
    return x


def fmpy_loop(inst: Instance, blocks: int) -> np.ndarray:
    """A user's loop over fmpy's FMU3Slave methods."""
    vr = [inst.vr["block.sensor.a_y"]]
    h = inst.n / FS
    out = []
    for b in range(blocks):
        inst.fmu.doStep(b * h, h)
        out.append(inst.fmu.getFloat64(vr, nValues=inst.n))
    return np.concatenate(out)


def breakdown(a) -> None:
    from pittedgear.runner import BlockRunner, Record

    md = read_model_description(str(a.fmu3))
    unzipdir = extract(str(a.fmu3), str(Path(os.environ.get("TMPDIR", "/tmp")) / f"bench-fmi3-{os.getpid()}"))
    samples = round(a.stop_time * FS)
    print(f"\nbreakdown: {a.stop_time:g} s severe at {FS:.0f} Hz ({samples} samples), CPU time of this process, "
          f"median of {a.repeat}; load average {os.getloadavg()[0]:.2f} at the start")
    reference = None
    for n in (512, 4096, 65536):
        blocks = samples // n  # whole blocks only: the longest length covers fewer samples
        if blocks == 0:
            continue
        row = {}
        for name, loop in (("raw ctypes (the FMU)", raw_ctypes_loop), ("fmpy FMU3Slave loop", fmpy_loop)):
            cpu = []
            for _ in range(a.repeat):
                inst = Instance(unzipdir, md, n)
                c0 = time.process_time()
                x = loop(inst, blocks)
                cpu.append(time.process_time() - c0)
                inst.free()
            row[name] = statistics.median(cpu)
            if reference is None:
                reference = x
            k = min(len(x), len(reference))
            assert np.array_equal(x[:k].view(np.uint64), reference[:k].view(np.uint64)), (name, n)
        cpu = []
        with BlockRunner(unzipdir, md, instance_name="bench", block_length=n) as runner:
            for _ in range(a.repeat):
                c0 = time.process_time()
                sig, _ = runner.run({"pitting.level": 3}, Record(FS, 1 / FS, blocks * n / FS), ["sensor.a_y"])
                cpu.append(time.process_time() - c0)
        k = min(len(sig["sensor.a_y"]), len(reference))
        assert np.array_equal(sig["sensor.a_y"][:k].view(np.uint64), reference[:k].view(np.uint64))
        row["pittedgear BlockRunner (incl. init)"] = statistics.median(cpu)
        print(f"  block.length {n:6d} ({blocks} doSteps, {blocks * n} samples): "
              + ", ".join(f"{k} {v:.3f} s" for k, v in row.items()))
    inst = Instance(unzipdir, md, 512)
    vr = [inst.vr["block.count"]]
    calls = 20000
    c0 = time.process_time()
    for _ in range(calls):
        inst.fmu.getInt32(vr)
    per_call = (time.process_time() - c0) / calls
    inst.free()
    print(f"  fmpy's cost of one call (getInt32 of block.count): {per_call * 1e6:.1f} µs of CPU")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stop-time", type=float, default=10.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--breakdown", action="store_true", help="only the breakdown of the FMI 3.0 path")
    ap.add_argument("--fmu2", type=Path, default=ROOT / "target/fmu/PittedGearPair.fmu")
    ap.add_argument("--fmu3", type=Path, default=ROOT / "target/fmu/PittedGearPair-fmi3.fmu")
    a = ap.parse_args()
    if a.breakdown:
        breakdown(a)
    else:
        simulate_both(a)


if __name__ == "__main__":
    main()
