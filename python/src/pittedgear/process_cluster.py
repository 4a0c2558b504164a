"""A Dask cluster of separate processes on 127.0.0.1: one `dask scheduler` and single-threaded
`dask worker` processes, each under its nanny, started and stopped by the caller. It stands for a
user's own cluster, one that outlives the sweeps run on it with `--scheduler`: the sweep tests
and the sweep benchmark run on it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path


class ProcessCluster:
    """`workers` workers; `folder` takes the scheduler file; `scheduler_env`: environment
    variables for the scheduler alone (a Dask setting, say). `address` is the scheduler's."""

    def __init__(self, workers: int, folder: Path, scheduler_env: dict | None = None):
        from distributed import Client

        dask = Path(sys.executable).parent / "dask"
        file = Path(folder) / "scheduler.json"
        env = dict(os.environ, DASK_DISTRIBUTED__WORKER__DAEMON="False")
        quiet = {"stdout": subprocess.DEVNULL, "stderr": subprocess.DEVNULL}
        self.scheduler = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                                           "--no-dashboard", "--scheduler-file", file],
                                          env={**env, **(scheduler_env or {})}, **quiet)
        self.workers: list[subprocess.Popen] = []
        deadline = time.monotonic() + 60
        while not file.is_file() or not file.read_text().strip():
            if self.scheduler.poll() is not None or time.monotonic() > deadline:
                self.stop()
                raise RuntimeError("dask scheduler did not start")
            time.sleep(0.05)
        self.address = json.loads(file.read_text())["address"]
        self.workers = [subprocess.Popen([dask, "worker", self.address, "--host", "127.0.0.1", "--nworkers", "1",
                                          "--nthreads", "1", "--no-dashboard"], env=env, **quiet)
                        for _ in range(workers)]
        try:
            with Client(self.address, timeout="60s") as c:
                c.wait_for_workers(workers, timeout=120)
        except BaseException:
            self.stop()
            raise

    def worker_processes(self) -> list:
        """The worker processes the nannies run (what a crash takes down), as psutil processes."""
        import psutil

        # (each nanny also runs multiprocessing's resource tracker, which is not a worker)
        return [p for w in self.workers for p in psutil.Process(w.pid).children()
                if "spawn_main" in " ".join(p.cmdline())]

    def stop(self) -> None:
        procs = [*self.workers, self.scheduler]
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()
