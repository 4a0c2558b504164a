"""Runs a sweep's cases in Dask workers and streams the records into a Zarr store.

Each worker process unpacks the FMU once (a worker plugin, so a worker that joins or is
restarted after a crash gets it too) and runs every case it is given on one reused instance,
reset between cases: an FMI 3.0 archive through the block runner (a block of samples per
doStep), an FMI 2.0 archive one doStep per sample, with the same samples bit for bit; no FMU
instance crosses a process boundary, only start values go out and the signals come back
encoded as the store's chunks.
A Dask task is a batch of a few cases (`batch_sizes`): one task per short case would cost
as much CPU in Dask as in the FMU. The client alone writes the store as results arrive.

Store layout (xarray.open_zarr opens it): one array per recorded output, (case, time), chunked
one case per chunk; per-case coordinates: the labels (level, layout, pit sizes, custom pits,
speed, torque, SNR, repetition, noise seed) and the content hash; per-case status, error,
worker and simulation time; features of `feature_output` (sidebands around f_m, 2f_m, 3f_m,
mesh-harmonic lines, RMS, kurtosis); provenance in the root attributes."""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import shutil
import sys
import tempfile
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

# numcodecs at import: a worker imports this module when the plugin arrives, at start-up, not
# in its first case (10 ms there).
import numcodecs
import numpy as np

from . import __version__
from .spectra import MESH_LINES, add_noise, features, sideband_lines
from .spec import Case, Spec, SpecError, cases, check_against_fmu

PENDING, DONE, FAILED = 0, 1, 2
#: 2: per-case `chunk_stat`, the fingerprints of the stored signal chunks that let a resume skip
#: re-reading them. 3: `chunk_sha256`, the hash of the chunk files' bytes (2 hashed the samples).
STORE_FORMAT = 3
PLUGIN = "pittedgear-fmu"
PACKAGES = ("pittedgear", "fmpy", "numpy", "dask", "distributed", "zarr", "xarray")


class StoreMismatch(RuntimeError):
    pass


# ---------------------------------------------------------------------------------------------
# The worker side


from distributed.diagnostics.plugin import WorkerPlugin  # noqa: E402


#: glibc's mallopt parameters and the thresholds a worker runs its cases with, bytes: 32 MiB is
#: the largest mmap threshold glibc takes on 64-bit systems (a 10 s record at 51.2 kHz is 4 MB).
M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3
WORKER_MMAP_THRESHOLD, WORKER_TRIM_THRESHOLD = 32 << 20, 64 << 20
#: glibc's own starting mmap and trim thresholds.
GLIBC_MMAP_THRESHOLD, GLIBC_TRIM_THRESHOLD = 128 << 10, 128 << 10


def _glibc():
    import ctypes
    import platform

    if sys.platform != "linux" or platform.libc_ver()[0] != "glibc":
        return None
    try:
        return ctypes.CDLL(None)
    except OSError:
        return None


def keep_freed_memory(keep: bool = True) -> bool:
    """Lets this process's malloc keep the memory a case frees for the next case (`keep`), or
    puts its thresholds back (`keep=False`: the trim threshold of the process's environment,
    which is how Dask starts a worker, else glibc's). Dask's nanny starts workers with
    MALLOC_TRIM_THRESHOLD_=65536, and setting it switches off glibc's adaptive mmap threshold
    too: every array of a case (a signal of a second at 51.2 kHz is 400 kB) is then mapped
    and unmapped, its pages faulted in anew, case after case, and a case's noise, features,
    encoding and hashing took 2.5 ms in a worker against 1.5 ms in a plain process
    (docs/benchmarks.md). What the thresholds let a worker hold on to is a few signals'
    worth. False where this is not glibc (nothing to do)."""
    libc = _glibc()
    if libc is None:
        return False
    if keep:
        mmap, trim = WORKER_MMAP_THRESHOLD, WORKER_TRIM_THRESHOLD
    else:
        mmap = GLIBC_MMAP_THRESHOLD
        try:
            trim = int(os.environ.get("MALLOC_TRIM_THRESHOLD_", GLIBC_TRIM_THRESHOLD))
        except ValueError:  # glibc ignores a value it cannot read
            trim = GLIBC_TRIM_THRESHOLD
    ok = libc.mallopt(M_MMAP_THRESHOLD, mmap) == 1 and libc.mallopt(M_TRIM_THRESHOLD, trim) == 1
    if not keep:
        libc.malloc_trim(0)
    return ok


class FmuPlugin(WorkerPlugin):
    """Worker plugin: unpacks the FMU into the worker's own temporary directory at setup and
    keeps one Runner for the worker's life, with malloc told to keep what a case frees
    (`keep_freed_memory`; put back at teardown, so a worker of an existing cluster goes on as
    it was). Registered with `Client.register_plugin`."""

    def __init__(self, fmu_bytes: bytes, fmu_sha256: str):
        self.fmu_bytes = fmu_bytes
        self.fmu_sha256 = fmu_sha256
        self.runner = None
        self.dir = None
        self.kept_memory = False

    def setup(self, worker=None):
        from .fmu import extract_fmu
        from .runner import runner_for

        self.kept_memory = keep_freed_memory()
        self.dir = tempfile.mkdtemp(prefix="pittedgear-worker-")
        archive = Path(self.dir) / "model.fmu"
        archive.write_bytes(self.fmu_bytes)
        if hashlib.sha256(archive.read_bytes()).hexdigest() != self.fmu_sha256:
            raise RuntimeError("the FMU arrived damaged at the worker (sha256 differs)")
        self.runner = runner_for(extract_fmu(archive, Path(self.dir) / "unzipped"), instance_name="sweep")
        self.fmu_bytes = b""  # not kept twice in memory

    def teardown(self, worker=None):
        if self.runner is not None:
            self.runner.close()
        if self.kept_memory:
            keep_freed_memory(False)
        if self.dir:
            shutil.rmtree(self.dir, ignore_errors=True)


def _plugin():
    from distributed import get_worker

    plugin = get_worker().plugins.get(PLUGIN)
    if plugin is None or plugin.runner is None:
        raise RuntimeError("this worker has no FMU (the plugin was not set up)")
    return plugin


@dataclass(frozen=True)
class Task:
    """What a worker needs for one case (small: start values and settings, not the FMU)."""

    index: int
    hash: str
    fmu_sha256: str
    values: dict
    sample_rate: float
    transient: float
    duration: float
    outputs: tuple
    snr_db: float
    noise_seed: int
    feature_output: str
    mesh_hz: float
    shaft_hz: float
    encoder: "ChunkEncoder"


def record_case(task: Task, runner) -> dict:
    """Runs one case on `runner`: the recorded outputs (with noise at the case's SNR, seeded by
    the case) as the store's chunks, their digest, the features and timings. A failure is
    returned as its message, not raised. Encoding and hashing here, in the worker, leave the
    client (on the same cores in a local cluster) only the file writes."""
    from .runner import Record

    t0 = time.perf_counter()
    t1 = t0
    try:
        signals, seconds = runner.run(task.values, Record(task.sample_rate, task.transient, task.duration),
                                      list(task.outputs))
        t1 = time.perf_counter()
        signals = {name: add_noise(x, task.snr_db, task.noise_seed + k)
                   for k, (name, x) in enumerate(signals.items())}
        feats = features(signals[task.feature_output], task.sample_rate, task.mesh_hz, task.shaft_hz)
        chunks = {name: task.encoder.encode(x) for name, x in signals.items()}
        digest = chunk_digest(c for parts in chunks.values() for c in parts)
        error = ""
    except Exception as e:  # recorded with the case; the sweep goes on
        chunks, digest, feats, seconds, error = None, "", None, math.nan, f"{type(e).__name__}: {e}"
    t2 = time.perf_counter()
    return {"index": task.index, "hash": task.hash, "chunks": chunks, "chunk_sha256": digest, "features": feats,
            "seconds": seconds, "task_seconds": t2 - t0, "post_seconds": t2 - t1 if not error else 0.0,
            "error": error}


def run_tasks(tasks: list[Task]) -> list[dict]:
    """The Dask task: a batch of cases, one after the other, on this worker's runner."""
    from distributed import get_worker

    plugin = _plugin()
    address = get_worker().address
    out = []
    for task in tasks:
        if plugin.fmu_sha256 != task.fmu_sha256:
            raise RuntimeError("this worker holds another FMU than the sweep's")
        out.append({**record_case(task, plugin.runner), "worker": address})
    return out


#: Most cases one Dask task runs. A task costs the scheduler, the worker and the client a few ms
#: of CPU each, as much as a short case (a second at 51.2 kHz on the FMI 3.0 block path takes
#: under 20 ms); a killed worker costs the batch it was running, which reruns.
MAX_CASES_PER_TASK = 8


def batch_sizes(cases: int, workers: int, cases_per_task: int | None = None) -> list[int]:
    """How many cases each Dask task runs, in the order they are submitted: `cases_per_task`
    each if given, else shrinking batches (guided self-scheduling): each a quarter of what is
    left per worker, between 1 and MAX_CASES_PER_TASK. Long batches while much is left keep
    Dask's cost per case low; single cases at the end leave no worker idle while another
    finishes a long batch (with equal batches of 4, one of two workers sat idle for 83-95 ms
    at the end of a 64-case sweep of 18 ms cases)."""
    if cases_per_task:
        return [min(cases_per_task, cases - i) for i in range(0, cases, cases_per_task)]
    sizes, left = [], cases
    while left:
        size = max(1, min(MAX_CASES_PER_TASK, -(-left // (4 * max(1, workers)))))
        sizes.append(size)
        left -= size
    return sizes


# ---------------------------------------------------------------------------------------------
# The store


REAL_TYPES = ("Real", "Float64")  # FMI 2.0, FMI 3.0
INTEGER_TYPES = ("Integer", "Enumeration", "Int32", "Int64", "UInt64")


def fmu_defaults(md) -> dict:
    out = {}
    for v in md.modelVariables:
        if v.start is None or getattr(v, "dimensions", None):
            continue
        if v.type in REAL_TYPES:
            out[v.name] = float(v.start)
        elif v.type in INTEGER_TYPES:
            out[v.name] = int(v.start)
        else:
            out[v.name] = v.start
    return out


def package_versions() -> dict:
    out = {"python": platform.python_version()}
    for p in PACKAGES:
        try:
            out[p] = version(p)
        except PackageNotFoundError:
            out[p] = "not installed"
    return out


def chunk_digest(parts) -> str:
    """sha256 of a case's chunk files, their bytes in output and chunk order. Hashing what the
    files hold, not the decoded samples, is the cheaper of the two (the compressed bytes are
    about half the samples) and a resume checks them without decoding; equal bytes decode to
    equal samples."""
    h = hashlib.sha256()
    for data in parts:
        h.update(data)
    return h.hexdigest()


LABELS = ("level", "layout", "pit_u", "pit_a", "pit_b", "pit_depth", "custom_pits", "speed_rpm", "torque",
          "snr_db", "repetition", "noise_seed", "case_hash")
UNITS = {"pit_u": "mm", "pit_a": "mm", "pit_b": "mm", "pit_depth": "mm", "speed_rpm": "rpm", "torque": "N.m",
         "snr_db": "dB", "time": "s", "seconds": "s", "sideband_hz": "Hz", "rms": "m/s2"}


def signal_codec():
    """The signals' compression: LZ4 after byte shuffling (blosc) packs the gear pair's signals
    as tightly as zarr's default (zstd) in about a third of the CPU time (docs/benchmarks.md)."""
    from zarr.codecs import BloscCodec

    return BloscCodec(cname="lz4", clevel=5, shuffle="shuffle", typesize=8)


@dataclass(frozen=True)
class ChunkEncoder:
    """Encodes one case's samples of a signal array (case x time, one case per chunk row) into
    the bytes of its chunk files, as zarr would: little-endian float64, the last chunk padded
    with the fill value to the full chunk length, then blosc. Made from the array's own
    metadata (`of`), which must hold exactly that codec chain; the sweep tests hold its bytes
    against zarr's."""

    samples: int
    chunk_length: int
    fill_value: float
    cname: str
    clevel: int
    shuffle: int
    typesize: int
    blocksize: int

    @classmethod
    def of(cls, array) -> "ChunkEncoder":
        from zarr.codecs import BloscCodec, BytesCodec

        codecs = array.metadata.codecs
        ok = (len(codecs) == 2 and isinstance(codecs[0], BytesCodec) and codecs[0].endian.value == "little"
              and isinstance(codecs[1], BloscCodec) and array.dtype == np.dtype("float64")
              and array.chunks[0] == 1)
        if not ok:
            raise StoreMismatch(f"signal array {array.path}: codecs {codecs}, chunks {array.chunks}: not the "
                                "little-endian float64 + blosc layout of one case per chunk row this package writes")
        b = codecs[1]
        shuffle = {"noshuffle": numcodecs.Blosc.NOSHUFFLE, "shuffle": numcodecs.Blosc.SHUFFLE,
                   "bitshuffle": numcodecs.Blosc.BITSHUFFLE}[b.shuffle.value]
        return cls(samples=array.shape[1], chunk_length=array.chunks[1], fill_value=float(array.fill_value),
                   cname=b.cname.value, clevel=b.clevel, shuffle=shuffle, typesize=b.typesize,
                   blocksize=b.blocksize)

    def encode(self, x: np.ndarray) -> list[bytes]:
        x = np.ascontiguousarray(x, dtype="<f8")
        if x.shape != (self.samples,):
            raise ValueError(f"{x.shape[0]} samples for an array of {self.samples}")
        codec = numcodecs.Blosc(cname=self.cname, clevel=self.clevel, shuffle=self.shuffle,
                                blocksize=self.blocksize, typesize=self.typesize)
        out = []
        for start in range(0, self.samples, self.chunk_length):
            chunk = x[start:start + self.chunk_length]
            if len(chunk) < self.chunk_length:
                chunk = np.concatenate([chunk, np.full(self.chunk_length - len(chunk), self.fill_value, "<f8")])
            out.append(bytes(codec.encode(chunk)))
        return out


def _create(out: Path, spec: Spec, case_list: list[Case], provenance: dict, feature_output: str):
    import zarr

    n, t = len(case_list), round(spec.duration * spec.sample_rate)
    root = zarr.open_group(str(out), mode="w", zarr_format=3)
    lines = sideband_lines(1.0, 0.0)

    def arr(name, data=None, *, dims, dtype=None, shape=None, chunks=None, fill=None, attrs=None, compressors="auto"):
        # The attributes go in with the array's metadata: set afterwards, each is one more
        # metadata write (a few ms each, about 40 of them for a new store).
        attributes = {**({"units": UNITS[name]} if name in UNITS else {}), **(attrs or {})}
        if data is not None:
            data = np.asarray(data)
            a = root.create_array(name, shape=data.shape, dtype=data.dtype if dtype is None else dtype,
                                  chunks=chunks or data.shape, dimension_names=dims, fill_value=fill,
                                  attributes=attributes)
            a[...] = data
        else:
            a = root.create_array(name, shape=shape, dtype=dtype, chunks=chunks or shape,
                                  dimension_names=dims, fill_value=fill, compressors=compressors,
                                  attributes=attributes)
        return a

    label = {
        "level": [c.level for c in case_list], "layout": [c.layout for c in case_list],
        **{f"pit_{k}": [c.pits_mm[k] for c in case_list] for k in ("u", "a", "b", "depth")},
        "custom_pits": [c.custom_pits for c in case_list],
        "speed_rpm": [c.speed_rpm for c in case_list], "torque": [c.torque for c in case_list],
        "snr_db": [c.snr_db for c in case_list], "repetition": [c.repetition for c in case_list],
        "noise_seed": np.array([c.noise_seed for c in case_list], dtype=np.int64),
        "case_hash": [c.hash for c in case_list],
    }
    arr("case", np.arange(n, dtype=np.int64), dims=["case"])
    from .runner import Record

    arr("time", Record(spec.sample_rate, spec.transient, spec.duration).times(), dims=["time"],
        attrs={"long_name": "time from the start of the simulation (the transient is not stored)"})
    arr("line", [r["line"] for r in lines], dims=["line"], dtype=str)
    arr("harmonic", np.arange(1, MESH_LINES + 1, dtype=np.int64), dims=["harmonic"])
    for k, v in label.items():
        arr(k, np.asarray(v, dtype=str) if isinstance(v[0], str) else np.asarray(v), dims=["case"],
            dtype=str if isinstance(v[0], str) else None)
    coords = " ".join(LABELS)
    per_case = {"status": (np.int8, PENDING), "seconds": (np.float64, math.nan), "rms": (np.float64, math.nan),
                "kurtosis": (np.float64, math.nan)}
    for name, (dtype, fill) in per_case.items():
        arr(name, shape=(n,), dtype=dtype, dims=["case"], fill=fill, chunks=(n,), attrs={"coordinates": coords})
    for name in ("error", "worker", "chunk_sha256", "chunk_stat"):
        arr(name, np.full(n, "", dtype=object), dims=["case"], dtype=str, attrs={"coordinates": coords})
    arr("sideband", shape=(n, len(lines)), dtype=np.float64, dims=["case", "line"], fill=math.nan,
        chunks=(n, len(lines)), attrs={"coordinates": coords, "units": "m/s2"})
    arr("sideband_hz", shape=(n, len(lines)), dtype=np.float64, dims=["case", "line"], fill=math.nan,
        chunks=(n, len(lines)), attrs={"coordinates": coords})
    arr("mesh_harmonic", shape=(n, MESH_LINES), dtype=np.float64, dims=["case", "harmonic"], fill=math.nan,
        chunks=(n, MESH_LINES), attrs={"coordinates": coords, "units": "m/s2"})
    chunk_t = max(1, min(t, 1 << 17))
    for o in spec.outputs:
        arr(o, shape=(n, t), dtype=np.float64, dims=["case", "time"], fill=math.nan, chunks=(1, chunk_t),
            compressors=signal_codec(),
            attrs={"coordinates": coords})
    # One metadata write (`attrs.update` writes once per key).
    root.update_attributes({**provenance, "store_format": STORE_FORMAT, "feature_output": feature_output,
                            "status_codes": {"pending": PENDING, "done": DONE, "failed": FAILED}})
    return root


def chunk_files(root, signals: list, i: int) -> list[Path]:
    """The files of the local store `root` that hold case `i`'s samples in the arrays `signals`
    (opened once by the caller: opening an array reads its metadata from the store, which costs
    more than the stat of its chunk files)."""
    base = Path(root.store.root)
    files = []
    for a in signals:
        encode = a.metadata.chunk_key_encoding.encode_chunk_key
        files += [base / a.path / encode((i, j)) for j in range(-(-a.shape[1] // a.chunks[1]))]
    return files


def chunk_fingerprint(files: list[Path]) -> str:
    """Size, inode, modification and change time (ns) of each file: any write to a file changes
    its change time, which no program can set back (only the clock), so an unchanged
    fingerprint means the bytes hashed when it was taken are still there. '' if one is missing."""
    try:
        return json.dumps([[st.st_size, st.st_ino, st.st_mtime_ns, st.st_ctime_ns]
                           for st in (os.stat(f) for f in files)])
    except OSError:
        return ""


def _open_for_resume(out: Path, case_list: list[Case], spec: Spec, *, verify: bool = False):
    """Opens the store of this sweep and says which cases are done. A case counts as done when
    its chunk files hash to its stored `chunk_sha256`: taken as given where the fingerprint of
    those files is the one taken when they were written (a stat per file, no byte read),
    re-hashed from the files otherwise (or everywhere with `verify`), and its fingerprint
    renewed when they still match (a copied store is re-hashed once)."""
    import zarr

    try:
        root = zarr.open_group(str(out), mode="r+")
        stored = root["case_hash"][...]
        status = root["status"][...]
    except Exception as e:
        raise StoreMismatch(f"{out} exists but is not a sweep store this package can resume ({e}); "
                            "choose another --out or pass --overwrite") from None
    fmt = root.attrs.get("store_format")
    if fmt != STORE_FORMAT:
        raise StoreMismatch(f"{out} is a sweep store of format {fmt}, this package writes format {STORE_FORMAT}; "
                            "choose another --out or pass --overwrite")
    mine = np.asarray([c.hash for c in case_list], dtype=str)
    if stored.shape != mine.shape or not np.array_equal(stored, mine):
        raise StoreMismatch(f"{out} holds another sweep (its cases' content hashes differ from this spec's); "
                            "choose another --out or pass --overwrite")
    digests = root["chunk_sha256"][...]
    stats = root["chunk_stat"][...]
    done = np.zeros(len(case_list), dtype=bool)
    renewed = False
    signal_arrays = [root[o] for o in spec.outputs]
    for i in np.flatnonzero(status == DONE):
        files = chunk_files(root, signal_arrays, i)
        now = chunk_fingerprint(files)
        if now and now == stats[i] and not verify:
            done[i] = True
            continue
        try:
            done[i] = chunk_digest(f.read_bytes() for f in files) == digests[i]
        except OSError:  # a chunk file is missing
            continue
        if done[i] and now != stats[i]:
            stats[i] = now
            renewed = True
    if renewed:
        root["chunk_stat"][...] = stats
    return root, done


def write_file(path: Path, data: bytes) -> None:
    """Writes one chunk file in full, as zarr's local store does: through a temporary file
    renamed over the old one, so that a reader never sees half a chunk."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.partial")
    try:
        tmp.write_bytes(data)
    except FileNotFoundError:  # a case's first chunk: its directory is made once, not per file
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp.write_bytes(data)
    os.replace(tmp, path)


#: The per-case arrays besides the signals; `status` goes last in every flush.
PER_CASE = ("error", "worker", "seconds", "rms", "kurtosis", "sideband", "sideband_hz", "mesh_harmonic",
            "chunk_sha256", "chunk_stat", "status")
#: Longest time a finished case's per-case values wait in memory before they are flushed, s.
FLUSH_SECONDS = 2.0


class StoreWriter:
    """Writes results into the store: each case's chunk files (encoded by the worker) when it
    arrives, the per-case values (status, features, hashes, …: one chunk each for all cases)
    gathered in memory and flushed together, at most every FLUSH_SECONDS and at the end, `status` last. So a
    case counts as done only once everything of it is in the store, and a sweep pays about a
    dozen small chunk writes per flush instead of per case; a crash loses at most the cases
    not yet flushed (a resume runs them again)."""

    def __init__(self, root, spec: Spec):
        self.root, self.spec = root, spec
        # Opened once: each opening reads the array's metadata from the store.
        self.signal_arrays = {o: root[o] for o in spec.outputs}
        self.signal_list = list(self.signal_arrays.values())
        encoders = {repr(e): e for e in map(ChunkEncoder.of, self.signal_arrays.values())}  # NaN != NaN
        if len(encoders) != 1:
            raise StoreMismatch(f"the signal arrays are encoded differently: {list(encoders)}")
        #: How the workers encode the samples of every signal array (all alike).
        self.encoder = next(iter(encoders.values()))
        self.meta_arrays = {name: root[name] for name in PER_CASE}
        self.meta = {name: a[...] for name, a in self.meta_arrays.items()}
        self.dirty = False
        self.last_flush = -math.inf
        self.write_seconds = 0.0

    def add(self, result: dict) -> None:
        t0 = time.perf_counter()
        i, m = result["index"], self.meta
        m["worker"][i] = result.get("worker", "")
        if result["error"]:
            m["error"][i] = result["error"]
            m["status"][i] = FAILED
        else:
            f = result["features"]
            files = chunk_files(self.root, self.signal_list, i)
            for path, data in zip(files, (c for o in self.signal_arrays for c in result["chunks"][o]), strict=True):
                write_file(path, data)
            for name in ("sideband", "sideband_hz", "mesh_harmonic", "rms", "kurtosis"):
                m[name][i] = f[name]
            m["seconds"][i] = result["seconds"]
            m["error"][i] = ""
            m["chunk_sha256"][i] = result["chunk_sha256"]
            m["chunk_stat"][i] = chunk_fingerprint(files)
            m["status"][i] = DONE
        self.dirty = True
        if time.perf_counter() - self.last_flush >= FLUSH_SECONDS:
            self.flush()
        self.write_seconds += time.perf_counter() - t0

    def flush(self) -> None:
        if not self.dirty:
            return
        for name in PER_CASE:  # status last
            self.meta_arrays[name][...] = self.meta[name]
        self.dirty = False
        self.last_flush = time.perf_counter()


# ---------------------------------------------------------------------------------------------


@dataclass
class Summary:
    cases: int
    skipped: int
    done: int
    failed: list[tuple[int, str]]
    seconds: float
    simulation_seconds: float
    task_seconds: float
    workers: int
    startup_seconds: float = 0.0  # of `seconds`: until the workers held the FMU
    teardown_seconds: float = 0.0  # of `seconds`: after the last case was written (cluster closed, metadata)
    write_seconds: float = 0.0  # of `seconds`: the client writing the store
    post_seconds: float = 0.0  # summed over the cases: noise, features, encoding, hashing, in the workers
    client_cpu_seconds: float = 0.0  # CPU time of this process while cases ran (local cluster: with the scheduler)


def prepare(spec: Spec):
    """Everything before the first run: the FMU read, the spec checked against it (layouts
    tried by initializing it), the case list. Raises SpecError."""
    from fmpy import read_model_description

    from .fmu import extract_fmu, file_sha256
    from .runner import BlockRunner, runner_for

    if not spec.fmu.is_file():
        raise SpecError(spec.path, [("fmu", spec.line("fmu"),
                                     f"{spec.fmu} does not exist (build it with `cargo run --release -p fmu-build`)")])
    sha = file_sha256(spec.fmu)
    tmp = tempfile.mkdtemp(prefix="pittedgear-check-")
    try:
        unzipdir = extract_fmu(spec.fmu, tmp)
        md = read_model_description(unzipdir)
        with runner_for(unzipdir, md, instance_name="spec-check") as runner:
            block_outputs = runner.block_outputs if isinstance(runner, BlockRunner) else None
            check_against_fmu(spec, md, runner.initialize_only, block_outputs)
            stepping = ({"runner": "blocks", "block_length": runner.block_length} if block_outputs is not None
                        else {"runner": "per sample"})
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    defaults = fmu_defaults(md)
    case_list = cases(spec, defaults, sha)
    provenance = {
        "fmu_sha256": sha, "fmu_file": spec.fmu.name, "fmu_model_name": md.modelName, "fmu_guid": md.guid,
        "fmu_version": md.version or "", "fmu_generation_tool": md.generationTool or "",
        "fmi_version": md.fmiVersion, **stepping, "spec_file": spec.path.name, "spec_toml": spec.text,
        "spec": {"duration": spec.duration, "transient": spec.transient, "sample_rate": spec.sample_rate,
                 "outputs": spec.outputs, "repetitions": spec.repetitions, "seed": spec.seed,
                 "levels": spec.levels, "speed_rpm": spec.speed_rpm, "torque": spec.torque,
                 "snr_db": [x if math.isfinite(x) else "inf" for x in spec.snr_db],
                 "pit_sampling": spec.pit_sampling, "pit_variants_mm": spec.pit_variants,
                 "custom": [{"name": c["name"], "pits": c["pits"]} for c in spec.custom],
                 "parameters": spec.parameters},
        "packages": package_versions(),
    }
    z1 = spec.parameters.get("pinion.teeth", defaults["pinion.teeth"])
    return sha, case_list, provenance, z1


def _connect(scheduler: str | None, workers: int | None):
    """The Dask client and the local cluster it owns (None on an existing cluster)."""
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler, timeout="30s"), None
    cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=40)
    return Client(cluster), cluster


def _connect_in_background(scheduler: str | None, workers: int | None) -> Future:
    pool = ThreadPoolExecutor(1, thread_name_prefix="pittedgear-connect")
    try:
        return pool.submit(_connect, scheduler, workers)
    finally:
        pool.shutdown(wait=False)  # the submitted call still runs to its end


def _disconnect(client, cluster, *, scheduler: str | None) -> None:
    if scheduler:
        try:  # an existing cluster outlives the sweep: its workers let go of the FMU
            client.unregister_worker_plugin(PLUGIN)
        except Exception:
            pass
    client.close()
    if cluster is not None:
        cluster.close()


def run(spec: Spec, out: Path, *, scheduler: str | None = None, workers: int | None = None,
        overwrite: bool = False, progress: bool = True, verify: bool = False, cases_per_task: int | None = None,
        log=print) -> Summary:
    """Runs the sweep `spec` into the store `out` (resuming it if it holds this sweep; `verify`:
    re-hash every stored case's chunk files instead of trusting unchanged ones;
    `cases_per_task`: the batch size of a Dask task, default shrinking batches, `batch_sizes`)."""
    sha, case_list, provenance, z1 = prepare(spec)
    feature_output = "sensor.a_y" if "sensor.a_y" in spec.outputs else spec.outputs[0]
    out = Path(out)
    resume = out.exists() and not overwrite
    t0 = time.perf_counter()
    # A new store runs every case, so the workers can start while it is created (about a
    # fifth of a second of metadata writes; a resume learns what is left only from the store).
    connecting = _connect_in_background(scheduler, workers) if case_list and not resume else None
    try:
        if resume:
            root, done = _open_for_resume(out, case_list, spec, verify=verify)
        else:
            if out.exists():
                shutil.rmtree(out)
            root, done = _create(out, spec, case_list, provenance, feature_output), np.zeros(len(case_list), bool)
    except BaseException:
        if connecting is not None and connecting.exception() is None:
            _disconnect(*connecting.result(), scheduler=scheduler)
        raise
    todo = [c for c in case_list if not done[c.index]]
    skipped = len(case_list) - len(todo)
    if skipped:
        log(f"resuming {out}: {skipped} of {len(case_list)} cases done (content hashes match), {len(todo)} to run")
    failed: list[tuple[int, str]] = []
    sim = task = post = 0.0
    n_workers = 0
    writer = StoreWriter(root, spec)
    encoder = writer.encoder
    startup = 0.0
    if todo:
        from distributed import as_completed
        from tqdm import tqdm

        client, cluster = connecting.result() if connecting is not None else _connect(scheduler, workers)
        try:
            client.register_plugin(FmuPlugin(spec.fmu.read_bytes(), sha), name=PLUGIN)
            n_workers = len(client.scheduler_info(n_workers=-1)["workers"]) if scheduler else len(cluster.workers)
            startup = time.perf_counter() - t0
            tasks = [Task(index=c.index, hash=c.hash, fmu_sha256=sha, values=c.values,
                          sample_rate=spec.sample_rate, transient=spec.transient, duration=spec.duration,
                          outputs=tuple(spec.outputs), snr_db=c.snr_db, noise_seed=c.noise_seed,
                          feature_output=feature_output, mesh_hz=z1 * c.speed_rpm / 60,
                          shaft_hz=c.speed_rpm / 60, encoder=encoder) for c in todo]
            by_key = {}

            def submit(batch):
                key = f"pittedgear-cases-{batch[0].hash}-{len(batch)}"
                by_key[key] = batch
                return client.submit(run_tasks, batch, key=key, pure=False)

            starts = np.cumsum([0, *batch_sizes(len(tasks), n_workers, cases_per_task)])
            futures = as_completed([submit(tasks[a:b]) for a, b in zip(starts[:-1], starts[1:])])
            cpu0 = time.process_time()
            bar = tqdm(total=len(tasks), unit="case", disable=not progress, file=sys.stderr,
                       desc=f"sweep ({n_workers} workers)", smoothing=0.1)
            for fut in futures:
                batch = by_key.pop(fut.key)
                try:
                    results = fut.result()
                except Exception as e:  # the batch killed its worker every time it was tried
                    fut.release()
                    if len(batch) > 1:  # one case at a time, so that only the culprit fails
                        bar.write(f"a batch of {len(batch)} cases failed ({type(e).__name__}: {e}); "
                                  "its cases run again one at a time")
                        for t in batch:
                            futures.add(submit([t]))
                        continue
                    results = [{"index": batch[0].index, "hash": batch[0].hash, "error": f"{type(e).__name__}: {e}"}]
                for result in results:
                    writer.add(result)
                    if result["error"]:
                        failed.append((result["index"], result["error"]))
                        bar.write(f"case {result['index']} failed: {result['error']}")
                    else:
                        sim += result["seconds"]
                        task += result["task_seconds"]
                        post += result["post_seconds"]
                fut.release()
                bar.update(len(results))
            bar.close()
            cpu1 = time.process_time()
        finally:
            writer.flush()
            t_written = time.perf_counter()
            _disconnect(client, cluster, scheduler=scheduler)
    import zarr

    import warnings

    with warnings.catch_warnings():
        # zarr says consolidated metadata is not in the v3 spec yet; xarray reads it and
        # opens the store without one listing per array.
        warnings.simplefilter("ignore")
        zarr.consolidate_metadata(str(out))
    t_end = time.perf_counter()
    return Summary(cases=len(case_list), skipped=skipped, done=len(todo) - len(failed), failed=failed,
                   seconds=t_end - t0, simulation_seconds=sim, task_seconds=task, workers=n_workers,
                   startup_seconds=startup, teardown_seconds=t_end - t_written if todo else 0.0,
                   write_seconds=writer.write_seconds, post_seconds=post,
                   client_cpu_seconds=cpu1 - cpu0 if todo else 0.0)
