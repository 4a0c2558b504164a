"""Sweep speed: the same sweep (by default 64 cases x 1 s at 51.2 kHz) on both paths, the FMI 2.0
archive (one doStep per sample) and the FMI 3.0 archive (blocks), each on a local cluster of one
worker and of two, in turns, `--repeats` times each; medians of the wall time, the speed-up,
the sweep's own overhead per case and where it goes, and the time a resume of the finished
store takes (trusting unchanged chunk files, and with --verify re-hashing every case's samples).

    PY="$(bash scripts/venv.sh)"
    "$PY" examples/sweeps/benchmark.py [--repeats 3] [--cases 64] [--duration 1.0] [--paths fmi2,fmi3]
                                       [--cluster local|existing]

`--cluster existing` runs each sweep with `--scheduler` on a `dask scheduler` with one or two
`dask worker` processes that the benchmark starts on 127.0.0.1 beforehand and stops at the end:
a cluster that outlives its sweeps, whose start-up is only the FMU sent to its workers.

Overhead per case = (workers x the running time - sum of the cases' simulation times) / cases,
the running time being the wall time from the workers holding the FMU to the last case written:
everything but the FMU's initialization and stepping, as a share of the median case's
simulation time. It is split into what the numbers can tell apart: in the workers, noise,
features, encoding and hashing (`post`) and the rest of the task outside the FMU calls (`task`: reset, argument
conversion); in the client, writing the store (`write`, on the two cores the workers use); the
remainder is scheduling, moving the samples, the client's other work and workers idle at the
end. The client's CPU time per case (its process, which also runs the local cluster's
scheduler) is printed too: unlike the wall-time split it does not grow with the machine's load.
Start-up (the local cluster's processes, the FMU sent to and unpacked by each worker) and
teardown (the cluster closed, the store's metadata consolidated) are paid once per sweep, not
per case, and are reported apart; the wall time and its speed-up include them. The machine's
1-minute load average is printed with each run: the numbers mean
something only on an otherwise idle machine."""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

ARCHIVES = {"fmi2": "PittedGearPair.fmu", "fmi3": "PittedGearPair-fmi3.fmu"}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cases", type=int, default=64, help="a multiple of 4 (levels) x 4 (speeds)")
    p.add_argument("--duration", type=float, default=1.0)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--paths", default="fmi2,fmi3", help="which archives: fmi2, fmi3 or both")
    p.add_argument("--cluster", choices=("local", "existing"), default="local",
                   help="a local cluster started by each sweep (the default), or an existing one started here")
    p.add_argument("--fmu-dir", type=Path, default=Path(__file__).resolve().parents[2] / "target" / "fmu",
                   help="where PittedGearPair.fmu and PittedGearPair-fmi3.fmu are")
    args = p.parse_args(argv)
    if args.cases % 16:
        raise SystemExit("--cases must be a multiple of 16")
    paths = [x.strip() for x in args.paths.split(",")]
    if not paths or any(x not in ARCHIVES for x in paths):
        raise SystemExit(f"--paths: a comma-separated list of {', '.join(ARCHIVES)}")

    import xarray as xr
    from pittedgear.process_cluster import ProcessCluster
    from pittedgear.spec import load
    from pittedgear.sweep import run

    tmp = Path(tempfile.mkdtemp(prefix="pittedgear-bench-"))
    torques = ", ".join(str(15.0 + i) for i in range(args.cases // 16))
    specs = {}
    for path in paths:
        fmu = (args.fmu_dir / ARCHIVES[path]).resolve()
        if not fmu.is_file():
            raise SystemExit(f"{fmu} does not exist (cargo run --release -p fmu-build)")
        (tmp / f"{path}.toml").write_text(
            f'fmu = "{fmu}"\nduration = {args.duration}\ntransient = 0.0\nsample_rate = 51200\n'
            f'outputs = ["sensor.a_y"]\n[factors]\nlevel = ["healthy", "slight", "moderate", "severe"]\n'
            f"speed_rpm = [1500, 1800, 2100, 2400]\ntorque = [{torques}]\n")
        specs[path] = load(tmp / f"{path}.toml")
    rows = {(path, w): [] for path in paths for w in (1, 2)}
    clusters = {}
    try:
        if args.cluster == "existing":
            for w in (1, 2):
                (tmp / f"cluster-{w}").mkdir()
                clusters[w] = ProcessCluster(w, tmp / f"cluster-{w}")
        where = {w: {"scheduler": clusters[w].address} if clusters else {"workers": w} for w in (1, 2)}
        for r in range(args.repeats):
            for path in paths:
                for workers in (1, 2):
                    store = tmp / f"{path}-w{workers}.zarr"
                    load_before = os.getloadavg()[0]
                    t = time.perf_counter()
                    s = run(specs[path], store, overwrite=True, progress=False, log=lambda m: None, **where[workers])
                    wall = time.perf_counter() - t
                    load_after = os.getloadavg()[0]
                    assert s.done == args.cases and not s.failed and s.workers == workers, s
                    t = time.perf_counter()
                    again = run(specs[path], store, progress=False, log=lambda m: None, **where[workers])
                    resume = time.perf_counter() - t
                    assert again.skipped == args.cases, again
                    t = time.perf_counter()
                    again = run(specs[path], store, progress=False, verify=True, log=lambda m: None, **where[workers])
                    verify = time.perf_counter() - t
                    assert again.skipped == args.cases, again
                    sim = xr.open_zarr(store).seconds.values
                    running = s.seconds - s.startup_seconds - s.teardown_seconds
                    overhead = (workers * running - sim.sum()) / args.cases
                    x = {"wall": wall, "running": running, "startup": s.startup_seconds, "teardown": s.teardown_seconds,
                         "case": float(np.median(sim)), "overhead": overhead,
                         "post": s.post_seconds / args.cases,
                         "task": (s.task_seconds - s.simulation_seconds - s.post_seconds) / args.cases,
                         "write": s.write_seconds / args.cases, "client_cpu": s.client_cpu_seconds / args.cases,
                         "resume": resume, "verify": verify,
                         "load": (load_before, load_after)}
                    x["rest"] = x["overhead"] - x["post"] - x["task"] - x["write"]
                    rows[path, workers].append(x)
                    print(f"repeat {r + 1}, {path}, {workers} worker(s): {wall:.2f} s ({x['startup']:.2f} s start-up, "
                          f"{x['teardown']:.2f} s teardown), "
                          f"median case {x['case'] * 1000:.1f} ms, overhead {x['overhead'] * 1000:.1f} ms/case "
                          f"({x['overhead'] / x['case']:.1%}), resume {resume:.2f} s (--verify {verify:.2f} s), "
                          f"load {load_before:.2f} -> {load_after:.2f}", flush=True)
    finally:
        for c in clusters.values():
            c.stop()

    def med(path, w, k):
        return statistics.median(x[k] for x in rows[path, w])

    loads = [v for xs in rows.values() for x in xs for v in x["load"]]
    print(f"\n{args.cases} cases x {args.duration:g} s at 51.2 kHz, {args.cluster} cluster, medians of {args.repeats} "
          f"(os.cpu_count() = {os.cpu_count()}; 1-minute load average {min(loads):.1f} to {max(loads):.1f}, "
          f"median {statistics.median(loads):.1f}):")
    for path in paths:
        for w in (1, 2):
            print(f"  {path}, {w} worker(s): wall {med(path, w, 'wall'):.2f} s (start-up "
                  f"{med(path, w, 'startup'):.2f} s, running {med(path, w, 'running'):.2f} s, teardown "
                  f"{med(path, w, 'teardown'):.2f} s), median case {med(path, w, 'case') * 1000:.1f} ms, "
                  f"overhead {med(path, w, 'overhead') * 1000:.1f} ms/case = "
                  f"{med(path, w, 'overhead') / med(path, w, 'case'):.1%} of a case "
                  f"(workers: post {med(path, w, 'post') * 1000:.1f}, task {med(path, w, 'task') * 1000:.1f}; "
                  f"client: write {med(path, w, 'write') * 1000:.1f}; rest {med(path, w, 'rest') * 1000:.1f} ms; "
                  f"client CPU {med(path, w, 'client_cpu') * 1000:.1f} ms/case); "
                  f"resume of the finished store {med(path, w, 'resume'):.2f} s (re-hashing every case, "
                  f"--verify: {med(path, w, 'verify'):.2f} s)")
        print(f"  {path} speed-up 2 vs 1 workers: {med(path, 1, 'wall') / med(path, 2, 'wall'):.2f}x (wall), "
              f"{med(path, 1, 'running') / med(path, 2, 'running'):.2f}x (running)")
    if len(paths) == 2:
        for w in (1, 2):
            print(f"  fmi2 / fmi3 with {w} worker(s): {med('fmi2', w, 'wall') / med('fmi3', w, 'wall'):.2f}x (wall), "
                  f"{med('fmi2', w, 'case') / med('fmi3', w, 'case'):.2f}x (median case)")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
