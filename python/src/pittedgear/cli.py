"""`pittedgear sweep SPEC.toml --out DATA.zarr [--scheduler tcp://HOST:PORT]`."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="pittedgear", description="PittedGearPair from Python")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("sweep", help="run a dataset sweep into a Zarr store (resumes a store of the same sweep)",
                       description="Runs every case of SPEC.toml in Dask workers and writes the records to a "
                                   "Zarr store. Re-running the same command resumes: cases whose content hash "
                                   "and samples are in the store are skipped.")
    s.add_argument("spec", type=Path, help="the sweep spec (TOML)")
    s.add_argument("--out", type=Path, required=True, help="the Zarr store to write (a directory)")
    s.add_argument("--scheduler", help="address of a running dask.distributed scheduler, e.g. tcp://HOST:8786 "
                                       "(default: a local cluster of processes)")
    s.add_argument("--workers", type=int, help="processes of the local cluster (default: one per core)")
    s.add_argument("--cases-per-task", type=int,
                   help="cases one Dask task runs (default: up to 8, fewer as the sweep nears its end, so "
                        "that short cases do not cost more in Dask than in the FMU and no worker idles at the "
                        "end; a killed worker costs the batch it was running)")
    s.add_argument("--overwrite", action="store_true", help="replace a store that holds another sweep")
    s.add_argument("--verify", action="store_true",
                   help="on resume, re-hash every stored case's chunk files (default: only those that "
                        "changed since they were written)")
    s.add_argument("--no-progress", action="store_true", help="no progress bar")
    c = sub.add_parser("check", help="check a sweep spec against its FMU without running it")
    c.add_argument("spec", type=Path)
    args = p.parse_args(argv)

    from .spec import SpecError, load
    from .sweep import StoreMismatch, prepare, run

    try:
        spec = load(args.spec)
        if args.command == "check":
            _, case_list, _, _ = prepare(spec)
            print(f"{args.spec}: {len(case_list)} cases, {spec.duration:g} s each at {spec.sample_rate:g} Hz")
            return 0
        if args.workers is not None and args.workers < 1:
            p.error("--workers must be at least 1")
        if args.cases_per_task is not None and args.cases_per_task < 1:
            p.error("--cases-per-task must be at least 1")
        summary = run(spec, args.out, scheduler=args.scheduler, workers=args.workers, overwrite=args.overwrite,
                      progress=not args.no_progress, verify=args.verify, cases_per_task=args.cases_per_task)
    except SpecError as e:
        print(f"pittedgear: bad spec, nothing was run:\n{e}", file=sys.stderr)
        return 2
    except StoreMismatch as e:
        print(f"pittedgear: {e}", file=sys.stderr)
        return 2
    ran = summary.done + len(summary.failed)
    per_case = summary.simulation_seconds / summary.done if summary.done else float("nan")
    print(f"{args.out}: {summary.cases} cases, {summary.skipped} already done, {summary.done} run, "
          f"{len(summary.failed)} failed, in {summary.seconds:.1f} s on {summary.workers} workers"
          + (f" (start-up {summary.startup_seconds:.2f} s, teardown {summary.teardown_seconds:.2f} s; "
             f"simulation {per_case:.3f} s per case)" if ran else ""))
    for i, err in summary.failed:
        print(f"  case {i}: {err}", file=sys.stderr)
    return 1 if summary.failed else 0


if __name__ == "__main__":
    sys.exit(main())
