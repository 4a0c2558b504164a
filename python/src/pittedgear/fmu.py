"""Name-based access to one FMI 2.0 co-simulation instance through fmpy's `FMU2Slave` (`Slave`) or
one FMI 3.0 instance through its `FMU3Slave` (`Slave3`), a logger callback that records what the
FMU says, and the extraction of an archive once per process.

Everything here goes through fmpy's public API, the way a user's script would."""

from __future__ import annotations

import hashlib
import tempfile
from ctypes import byref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.fmi3 import FMU3Slave
from fmpy.logging import addLoggerProxy
from fmpy.simulation import simulate_fmu

FMI2_ERROR = 3
STATUS_LABELS = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]


@dataclass
class LogRecord:
    instance: str
    status: int
    category: str
    message: str


@dataclass
class LogSink:
    """The FMU's logger callback: keeps every message instead of printing it."""

    records: list[LogRecord] = field(default_factory=list)

    def __call__(self, env, instance, status, category, message):
        self.records.append(
            LogRecord(
                instance=(instance or b"").decode("utf-8", "replace"),
                status=status,
                category=(category or b"").decode("utf-8", "replace"),
                message=(message or b"").decode("utf-8", "replace"),
            )
        )

    def text(self, since: int = 0) -> str:
        return "\n".join(
            f"[{STATUS_LABELS[r.status] if 0 <= r.status < 6 else r.status}] "
            f"({r.category}) {r.message}"
            for r in self.records[since:]
        )


#: Every callbacks structure handed out, kept for the life of the process: fmpy's C logger
#: proxy forwards to the logger of the structure it last wrapped, for *every* structure, its
#: default one included, so a structure collected while an FMU may still log would leave the
#: proxy calling freed memory.
_CALLBACKS: list[fmi2CallbackFunctions] = []


def make_callbacks(sink: LogSink) -> fmi2CallbackFunctions:
    """FMI 2 callbacks whose (variadic) logger ends in `sink`, through fmpy's C logger proxy."""
    callbacks = fmi2CallbackFunctions()
    _CALLBACKS.append(callbacks)
    callbacks.logger = fmi2CallbackLoggerTYPE(sink)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    return callbacks


class _ByName:
    """Value references by variable name, from the model description (`self.vars`)."""

    def _load(self, slave_class, unzipdir, md, instance_name: str, sink: LogSink | None, guid: str | None = None):
        """Reads the model description (unless given) and loads the library."""
        self.md = md if md is not None else read_model_description(str(unzipdir))
        self.name = instance_name
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.sink = sink if sink is not None else LogSink()
        self.fmu = slave_class(
            guid=guid if guid is not None else self.md.guid,
            unzipDirectory=str(unzipdir),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=instance_name,
        )
        self.time = 0.0

    def _instantiate(self, **kwargs):
        try:
            self.fmu.instantiate(**kwargs)
        except Exception:
            self.fmu.freeLibrary()
            raise

    @property
    def variables(self) -> dict:
        return self.vars

    def vr(self, name: str) -> int:
        return self.vars[name].valueReference

    def vrs(self, names) -> list[int]:
        return [self.vars[n].valueReference for n in names]

    def get(self, name: str):
        raise NotImplementedError

    def get_many(self, names) -> np.ndarray:
        return np.array([self.get(n) for n in names], dtype=float)

    def free(self):
        self.fmu.freeInstance()


class Slave(_ByName):
    """One FMU2Slave of any FMI 2.0 co-simulation FMU, addressed by variable name (value
    references and types from its modelDescription.xml). The FMU's log messages end in
    `self.sink`."""

    def __init__(
        self,
        unzipdir,
        md=None,
        *,
        instance_name="instance",
        logging_on=False,
        sink: LogSink | None = None,
        guid: str | None = None,
    ):
        self._load(FMU2Slave, unzipdir, md, instance_name, sink, guid)
        self._callbacks = make_callbacks(self.sink)
        self._instantiate(callbacks=self._callbacks, loggingOn=logging_on)

    def set(self, values: dict):
        for name, value in values.items():
            v = self.vars[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                self.fmu.setString([v.valueReference], [str(value)])

    def get(self, name: str):
        v = self.vars[name]
        if v.type == "Real":
            return self.fmu.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return self.fmu.getBoolean([v.valueReference])[0]
        return self.fmu.getString([v.valueReference])[0]

    def initialize(self, values: dict | None = None, start_time=0.0, stop_time=None):
        self.fmu.setupExperiment(startTime=start_time, stopTime=stop_time)
        if values:
            self.set(values)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.time = start_time

    def step(self, h: float):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h


class Gear(Slave):
    """One instance of the gear pair FMU, addressed by variable name."""

    def __init__(self, unzipdir, md=None, *, instance_name="gear", **kwargs):
        super().__init__(unzipdir, md, instance_name=instance_name, **kwargs)


class Slave3(_ByName):
    """One FMU3Slave of an FMI 3.0 co-simulation FMU, addressed by variable name, its log
    messages in `self.sink`. FMI 3.0 hands each instance its own (non-variadic) logger, so unlike
    FMI 2.0 under fmpy every instance can keep a sink of its own."""

    #: fmpy's setter and getter per FMI 3.0 type of a scalar variable.
    SETTERS = {"Float64": "setFloat64", "Int32": "setInt32", "Int64": "setInt64", "UInt64": "setUInt64",
               "Boolean": "setBoolean", "String": "setString", "Enumeration": "setInt64"}
    GETTERS = {k: "g" + v[1:] for k, v in SETTERS.items()}
    CASTS = {"Float64": float, "Int32": int, "Int64": int, "UInt64": int, "Boolean": bool, "String": str,
             "Enumeration": int}

    def __init__(self, unzipdir, md=None, *, instance_name="instance", logging_on=False,
                 sink: LogSink | None = None):
        md = md if md is not None else read_model_description(str(unzipdir))
        if md.fmiVersion != "3.0" or md.coSimulation is None:
            raise ValueError(f"{unzipdir} is not an FMI 3.0 co-simulation FMU (fmiVersion {md.fmiVersion})")
        self._load(FMU3Slave, unzipdir, md, instance_name, sink)

        def log(env, status, category, message):
            self.sink(env, instance_name.encode(), status, category, message)

        self._instantiate(loggingOn=logging_on, logMessage=log)

    def set(self, values: dict):
        for name, value in values.items():
            v = self.vars[name]
            getattr(self.fmu, self.SETTERS[v.type])([v.valueReference], [self.CASTS[v.type](value)])

    def get(self, name: str):
        v = self.vars[name]
        return getattr(self.fmu, self.GETTERS[v.type])([v.valueReference])[0]


def simulate(unzipdir, md, **kwargs):
    """`simulate_fmu` on the extracted FMU with its parsed model description (so the archive
    is neither re-extracted nor re-parsed for every run)."""
    try:
        return simulate_fmu(str(unzipdir), model_description=md, **kwargs)
    finally:
        if kwargs.get("logger") is not None:
            # simulate_fmu wrapped the logger in callbacks of its own, which it has dropped,
            # while fmpy's proxy still forwards to it: point the proxy at a live logger before
            # the next FMU logs (the FMU warns of a coarse step even with logging off).
            make_callbacks(LogSink())


def real_outputs(md) -> list[str]:
    return [v.name for v in md.modelVariables if v.causality == "output" and v.type == "Real"]


def file_sha256(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def extract_fmu(fmu: Path | str, into: Path | str | None = None) -> str:
    """Unzips the archive into `into` (a new temporary directory by default); returns it."""
    into = str(into) if into is not None else tempfile.mkdtemp(prefix="pittedgear-fmu-")
    return extract(str(fmu), into)
