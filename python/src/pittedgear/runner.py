"""Runners that keep one instance of the gear pair FMU and run record after record on it,
resetting it between them (fmi2Reset/fmi3Reset put it back where instantiation left it), so a
sweep pays for loading the library and instantiating once per process, not once per case.

`Runner` steps the FMI 2.0 archive once per sample; `BlockRunner` steps the FMI 3.0 archive once
per block of samples (its `block.*` array outputs) and gives the same samples bit for bit;
`runner_for` picks the one that fits an extracted archive."""

from __future__ import annotations

import ctypes
import time
from dataclasses import dataclass

import numpy as np
from fmpy import read_model_description

from .fmu import LogSink, Slave, Slave3

#: The one sink of every Runner in this process: fmpy's C logger proxy forwards every
#: instance's messages to the logger it wrapped last, so per-runner sinks would catch each
#: other's messages; each runner picks its own out by instance name.
_SINK = LogSink()
_COUNT = [0]


@dataclass(frozen=True)
class Record:
    """What to record: `duration` seconds at `sample_rate` after a discarded `transient`."""

    sample_rate: float  # Hz
    transient: float  # s
    duration: float  # s

    @property
    def skipped(self) -> int:
        return round(self.transient * self.sample_rate)

    @property
    def samples(self) -> int:
        return round(self.duration * self.sample_rate)

    def times(self) -> np.ndarray:
        """Sample times, s from the start of the simulation."""
        return (self.skipped + np.arange(self.samples)) / self.sample_rate


class CaseError(RuntimeError):
    """A run the FMU refused or failed; the message carries what the FMU logged."""


class _Reusing:
    """What both runners share: one instance made on first use, reset before each later use
    (and made anew when a reset fails), the names checked against the model description."""

    def __init__(self, unzipdir, md, instance_name: str):
        self.unzipdir = str(unzipdir)
        self.md = md if md is not None else read_model_description(self.unzipdir)
        _COUNT[0] += 1
        self.instance_name = f"{instance_name}-{_COUNT[0]}"
        self.md_vars = {v.name: v for v in self.md.modelVariables}
        self.slave = None
        self._used = False
        self.runs = 0

    def _new_slave(self):
        raise NotImplementedError

    def _instance(self):
        if self.slave is None:
            self.slave = self._new_slave()
            self._used = False
        elif self._used:
            try:
                self.slave.fmu.reset()
            except Exception:
                # An instance that cannot be reset is dropped and a new one made.
                self.close()
                return self._instance()
        self._used = True
        return self.slave

    def _check_names(self, names) -> None:
        unknown = [n for n in names if n not in self.md_vars]
        if unknown:
            raise CaseError(f"the FMU has no variable {', '.join(map(repr, unknown))}")

    def _failure(self, since: int, e: Exception) -> CaseError:
        log = self._log(since)
        return CaseError(f"{log} ({e})" if log else str(e))

    def close(self) -> None:
        if self.slave is not None:
            try:
                self.slave.free()
            except Exception:
                pass
            self.slave = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Runner(_Reusing):
    """One instance of the FMI 2.0 FMU in `unzipdir`, run by `run` as often as needed, one
    doStep per sample."""

    def __init__(self, unzipdir, md=None, instance_name: str = "pittedgear"):
        super().__init__(unzipdir, md, instance_name)

    def _new_slave(self) -> Slave:
        return Slave(self.unzipdir, self.md, instance_name=self.instance_name, sink=_SINK)

    def run(self, values: dict, record: Record, outputs: list[str]) -> tuple[dict[str, np.ndarray], float]:
        """Sets `values` (parameters and inputs, by name) before initialization, steps in
        communication steps of 1/sample_rate and returns the outputs at the record's sample
        times, with the wall time the FMU took (initialization and stepping).

        Communication points are i·h and step sizes (i+1)·h − i·h, as fmpy's simulate_fmu makes
        them, so both give the same samples bit for bit."""
        self._check_names([*values, *outputs])
        slave = self._instance()
        since = len(slave.sink.records)
        k0, n, h = record.skipped, record.samples, 1.0 / record.sample_rate
        try:
            t0 = time.perf_counter()
            slave.fmu.setupExperiment(startTime=0.0, stopTime=(k0 + n - 1) * h)
            slave.set(values)
            slave.fmu.enterInitializationMode()
            slave.fmu.exitInitializationMode()
            m = len(outputs)
            x = np.empty((n, m))
            # fmpy's bound FMI functions (they raise on a bad status) with preallocated
            # buffers: this loop is the cost of a sweep, so it does nothing else.
            do_step, get_real, component = slave.fmu.fmi2DoStep, slave.fmu.fmi2GetReal, slave.fmu.component
            vr = (ctypes.c_uint * m)(*slave.vrs(outputs))
            value = (ctypes.c_double * m)()
            for i in range(k0):
                do_step(component, i * h, (i + 1) * h - i * h, 1)
            for j in range(n):
                get_real(component, vr, m, value)
                x[j] = value
                if j + 1 < n:
                    i = k0 + j
                    do_step(component, i * h, (i + 1) * h - i * h, 1)
            seconds = time.perf_counter() - t0
            slave.fmu.terminate()
        except Exception as e:
            raise self._failure(since, e) from None
        self._log(since)  # what a good run logged (a coarse-step warning) is not kept
        self.runs += 1
        return {name: np.ascontiguousarray(x[:, k]) for k, name in enumerate(outputs)}, seconds

    def _log(self, since: int) -> str:
        mine = [r.message for r in _SINK.records[since:] if r.instance == self.instance_name]
        del _SINK.records[since:]
        return "; ".join(mine).strip()

    def initialize_only(self, values: dict) -> None:
        """Initializes with `values` and terminates: the FMU's own check of a parameter set
        (a pit layout that does not fit the tooth is refused here), without stepping."""
        slave = self._instance()
        since = len(slave.sink.records)
        try:
            slave.fmu.setupExperiment(startTime=0.0)
            slave.set(values)
            slave.fmu.enterInitializationMode()
            slave.fmu.exitInitializationMode()
            slave.fmu.terminate()
        except Exception as e:
            log = self._log(since)
            raise CaseError(log or str(e)) from None


#: Samples per block the BlockRunner asks for (`block.length`, at most 65 536): fmpy's cost per
#: doStep is paid once per block, so longer blocks amortize it further (docs/benchmarks.md).
BLOCK_LENGTH = 4096
#: The FMU's largest `block.length`.
MAX_BLOCK_LENGTH = 65536
BLOCK_PREFIX = "block."


class BlockRunner(_Reusing):
    """One instance of the FMI 3.0 FMU in `unzipdir`, run by `run` as often as needed: each
    doStep of N/f_s fills the `block.<output>` arrays with N samples, which are read straight
    into the record. Every sample equals the FMI 2.0 `Runner`'s bit for bit (the FMU reaches
    each one by the same internal steps).

    `block_length` is the N asked for (shortened to the record when that is shorter); the
    sample rate is the record's, set as `block.sample_rate`. Only outputs that have a block
    array can be recorded (`block_outputs`)."""

    def __init__(self, unzipdir, md=None, instance_name: str = "pittedgear", *, block_length: int = BLOCK_LENGTH):
        super().__init__(unzipdir, md, instance_name)
        if self.md.fmiVersion != "3.0":
            raise ValueError(f"{unzipdir} is an FMI {self.md.fmiVersion} FMU; the BlockRunner needs FMI 3.0")
        if not 1 <= block_length <= MAX_BLOCK_LENGTH:
            raise ValueError(f"block_length must be from 1 to {MAX_BLOCK_LENGTH}, got {block_length}")
        self.block_length = int(block_length)
        self.sink = LogSink()

    @property
    def block_outputs(self) -> list[str]:
        """The scalar outputs that have a block array (`block.<name>`)."""
        return [n[len(BLOCK_PREFIX):] for n, v in self.md_vars.items()
                if n.startswith(BLOCK_PREFIX) and v.dimensions and n[len(BLOCK_PREFIX):] in self.md_vars]

    def _new_slave(self) -> Slave3:
        return Slave3(self.unzipdir, self.md, instance_name=self.instance_name, sink=self.sink)

    def _configure(self, slave: Slave3, length: int, sample_rate: float) -> None:
        """The structural parameters, in Configuration Mode (from Instantiated, where a reset
        leaves the instance with the defaults)."""
        slave.fmu.enterConfigurationMode()
        slave.fmu.setUInt64([slave.vr("block.length")], [length])
        slave.fmu.setFloat64([slave.vr("block.sample_rate")], [sample_rate])
        slave.fmu.exitConfigurationMode()

    def run(self, values: dict, record: Record, outputs: list[str]) -> tuple[dict[str, np.ndarray], float]:
        """As `Runner.run`: sets `values` before initialization and returns the outputs at the
        record's sample times (k/sample_rate for k = skipped … skipped + samples − 1) with the
        wall time of initialization and stepping; here in doSteps of up to `block_length`
        samples. Sample 0 (a record without transient) is the scalar output after
        initialization, which no block holds."""
        self._check_names([*values, *outputs])
        missing = [o for o in outputs if BLOCK_PREFIX + o not in self.md_vars]
        if missing:
            raise CaseError(f"the FMU has no block array for {', '.join(map(repr, missing))} "
                            f"(block outputs: {', '.join(self.block_outputs)})")
        slave = self._instance()
        since = len(self.sink.records)
        k0, n, fs = record.skipped, record.samples, record.sample_rate
        last = k0 + n - 1  # index k of the last sample
        length = max(1, min(self.block_length, last))
        m = len(outputs)
        try:
            t0 = time.perf_counter()
            self._configure(slave, length, fs)
            slave.set(values)
            slave.fmu.enterInitializationMode(startTime=0.0)
            slave.fmu.exitInitializationMode()
            # x[:, k] is sample k; the tail of `length` slots takes the last block's unused
            # elements (NaN from the FMU), so every block is read in place, with no copy.
            x = np.empty((m, last + 1 + length))
            if k0 == 0:
                x[:, 0] = [slave.get(o) for o in outputs]
            # fmpy's bound FMI functions (they raise on a bad status) with preallocated
            # arguments: this loop is the cost of a sweep, so it does nothing else.
            fmu = slave.fmu
            do_step, get_float64, get_int32, component = (fmu.fmi3DoStep, fmu.fmi3GetFloat64, fmu.fmi3GetInt32,
                                                          fmu.component)
            vrs = [(ctypes.c_uint * 1)(slave.vr(BLOCK_PREFIX + o)) for o in outputs]
            rows = [x[k] for k in range(m)]
            count_vr = (ctypes.c_uint * 1)(slave.vr("block.count"))
            count = (ctypes.c_int32 * 1)()
            flags = [ctypes.c_bool() for _ in range(3)]
            last_time = ctypes.c_double()
            out_args = (*map(ctypes.byref, flags), ctypes.byref(last_time))
            double_p = ctypes.POINTER(ctypes.c_double)
            taken = 0
            while taken < last:
                step = min(length, last - taken)
                t = taken / fs
                do_step(component, t, (taken + step) / fs - t, True, *out_args)
                get_int32(component, count_vr, 1, count, 1)
                if count[0] != step:
                    raise CaseError(f"block.count = {count[0]} after a step of {step} samples")
                if taken + step >= k0:  # a block wholly inside the transient is not read
                    for vr, row in zip(vrs, rows):
                        get_float64(component, vr, 1, row[taken + 1:].ctypes.data_as(double_p), length)
                taken += step
            seconds = time.perf_counter() - t0
            slave.fmu.terminate()
        except CaseError:
            raise
        except Exception as e:
            raise self._failure(since, e) from None
        self._log(since)
        self.runs += 1
        return {name: np.ascontiguousarray(x[k, k0:k0 + n]) for k, name in enumerate(outputs)}, seconds

    def _log(self, since: int) -> str:
        mine = [r.message for r in self.sink.records[since:]]
        del self.sink.records[since:]
        return "; ".join(mine).strip()

    def initialize_only(self, values: dict) -> None:
        """As `Runner.initialize_only`, on the FMI 3.0 instance."""
        slave = self._instance()
        since = len(self.sink.records)
        try:
            slave.set(values)
            slave.fmu.enterInitializationMode(startTime=0.0)
            slave.fmu.exitInitializationMode()
            slave.fmu.terminate()
        except Exception as e:
            log = self._log(since)
            raise CaseError(log or str(e)) from None


def runner_for(unzipdir, md=None, instance_name: str = "pittedgear", **kwargs) -> Runner | BlockRunner:
    """The runner for the extracted archive in `unzipdir`: a `BlockRunner` for FMI 3.0, a
    `Runner` for FMI 2.0."""
    md = md if md is not None else read_model_description(str(unzipdir))
    if md.fmiVersion == "3.0":
        return BlockRunner(unzipdir, md, instance_name, **kwargs)
    return Runner(unzipdir, md, instance_name)
