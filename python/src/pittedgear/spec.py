"""The sweep spec (a TOML file): what to record and the factors to vary, read and checked in
full before any case runs. Every mistake found is reported with the key and the line of the
file it is on.

    fmu = "target/fmu/PittedGearPair-fmi3.fmu"  # relative to this file; default: the built FMU
                            # (the FMI 3.0 archive, else the FMI 2.0 one; see below)
    duration = 1.0          # s recorded per case
    transient = 0.5         # s simulated first and discarded
    sample_rate = 51200     # Hz; the communication step is 1/sample_rate
    outputs = ["sensor.a_y"]
    repetitions = 1         # records per combination (they differ in their noise only)
    seed = 0                # of the noise and of random pit draws

    [factors]
    level = ["healthy", "slight", "moderate", "severe"]   # preset layouts
    speed_rpm = [1800]      # pinion speed at the start
    torque = [20.0]         # N.m on the pinion; the gear is loaded to balance it
    snr_db = [inf]          # additive Gaussian sensor noise; inf: none

    [factors.pits]          # pit sizes of the preset levels, mm: a list, or a range
    sampling = "grid"       # grid: {min, max, steps}; random: {min, max} and `draws`
    u = {min = 1.7, max = 2.1, steps = 3}
    depth = [0.3, 0.4]

    [[factors.custom]]      # a layout of its own ('u,z,a,b,depth; ...' in mm)
    name = "one deep pit"
    pits = "1.9, 10, 0.3, 0.2, 0.6"

    [parameters]            # more FMU start values, the same for every case
    "sensor.cutoff" = 8000.0

The archive decides how the cases are stepped: an FMI 3.0 archive (`PittedGearPair-fmi3.fmu`)
hands over a block of samples per doStep (`pittedgear.runner.BlockRunner`), an FMI 2.0 archive
(`PittedGearPair.fmu`) one sample per doStep (`Runner`). Both store the same samples bit for
bit; the blocks are 8-11× faster from Python, but only `sensor.a_y`, `mesh.force`,
`mesh.stiffness`, `mesh.dte` and `pinion.w` have block arrays, so a spec that records another
output names the FMI 2.0 archive (the check says so). Without `fmu`, $PGP_FMU, else the nearest
`target/fmu/` above the working directory: its FMI 3.0 archive, or its FMI 2.0 archive where
the FMI 3.0 one is missing. The content hash of a case covers the FMU file, so a store written
from one archive is not resumed from the other.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import PITTING_LEVELS

PIT_KEYS = ("u", "a", "b", "depth")
TOP_KEYS = {"fmu", "duration", "transient", "sample_rate", "outputs", "repetitions", "seed",
            "factors", "parameters"}
FACTOR_KEYS = {"level", "speed_rpm", "torque", "snr_db", "pits", "custom"}
PITS_KEYS = {"sampling", "draws", *PIT_KEYS}
CUSTOM_KEYS = {"name", "pits"}
#: Version of the case identity below: a change of what a case means changes every hash.
CASE_FORMAT = 1


class SpecError(ValueError):
    """A spec that cannot be run; `problems` lists (key, line, message)."""

    def __init__(self, path: Path | str, problems: list[tuple[str, int | None, str]]):
        self.path = str(path)
        self.problems = problems
        super().__init__("\n".join(
            f"{self.path}:{line or '?'}: `{key}`: {msg}" if key else f"{self.path}:{line or '?'}: {msg}"
            for key, line, msg in problems))


@dataclass
class Case:
    """One record of the sweep: its labels and the FMU start values that make it."""

    index: int
    level: str  # healthy, slight, moderate, severe or custom
    layout: str  # the level's name or the custom layout's name
    pits_mm: dict  # u, a, b, depth of the preset pits (NaN where no preset pits are cut)
    custom_pits: str
    speed_rpm: float
    torque: float
    snr_db: float
    repetition: int
    values: dict  # FMU start values
    noise_seed: int = 0
    hash: str = ""


@dataclass
class Spec:
    path: Path
    text: str
    fmu: Path
    duration: float
    transient: float
    sample_rate: float
    outputs: list[str]
    repetitions: int
    seed: int
    levels: list[str]
    speed_rpm: list[float]
    torque: list[float]
    snr_db: list[float]
    pit_variants: list[dict]  # each {u, a, b, depth} subset in mm (empty dict: FMU defaults)
    pit_sampling: str
    custom: list[dict]
    parameters: dict
    lines: dict = field(repr=False, default_factory=dict)

    def line(self, *key) -> int | None:
        return find_line(self.lines, key)


# ---------------------------------------------------------------------------------------------
# Where each key is: tomllib gives values only, so the source is scanned for key positions.

_HEADER = re.compile(r"^\s*(\[\[?)\s*(.+?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r"""^\s*((?:"[^"]*"|'[^']*'|[A-Za-z0-9_\-]+)(?:\s*\.\s*(?:"[^"]*"|'[^']*'|[A-Za-z0-9_\-]+))*)\s*=""")


def _split_key(key: str) -> tuple:
    parts = re.findall(r""""([^"]*)"|'([^']*)'|([A-Za-z0-9_\-]+)""", key)
    return tuple(a or b or c for a, b, c in parts)


def key_lines(text: str) -> dict[tuple, int]:
    """(table path…, key) → 1-based line of every key and table header in a TOML source;
    array-of-tables entries are numbered (("factors", "custom", 0, "name"))."""
    lines: dict[tuple, int] = {}
    table: tuple = ()
    counts: dict[tuple, int] = {}
    in_multiline = False
    for no, raw in enumerate(text.splitlines(), start=1):
        if in_multiline:
            if raw.count('"""') % 2 == 1 or raw.count("'''") % 2 == 1:
                in_multiline = False
            continue
        m = _HEADER.match(raw)
        if m and not _KEY.match(raw):
            path = _split_key(m.group(2))
            if m.group(1) == "[[":
                i = counts.get(path, 0)
                counts[path] = i + 1
                table = (*path, i)
            else:
                table = path
            lines.setdefault(table, no)
            continue
        k = _KEY.match(raw)
        if k:
            lines.setdefault((*table, *_split_key(k.group(1))), no)
            if raw.count('"""') % 2 == 1 or raw.count("'''") % 2 == 1:
                in_multiline = True
    return lines


def find_line(lines: dict, key: tuple) -> int | None:
    """The line of `key`, or of the nearest enclosing key or table that has one."""
    for n in range(len(key), 0, -1):
        if key[:n] in lines:
            return lines[key[:n]]
    return None


# ---------------------------------------------------------------------------------------------


#: The archives `cargo run -p fmu-build` packs, in the order a spec without `fmu` takes them:
#: the FMI 3.0 one first (a block of samples per doStep), the FMI 2.0 one where it is alone.
DEFAULT_ARCHIVES = ("PittedGearPair-fmi3.fmu", "PittedGearPair.fmu")


def default_fmu() -> Path:
    """$PGP_FMU, or target/fmu/PittedGearPair-fmi3.fmu (else target/fmu/PittedGearPair.fmu) in
    the working directory or the nearest directory above it that has one."""
    if os.environ.get("PGP_FMU"):
        return Path(os.environ["PGP_FMU"])
    here = Path.cwd().resolve()
    for d in (here, *here.parents):
        for name in DEFAULT_ARCHIVES:
            p = d / "target" / "fmu" / name
            if p.is_file():
                return p
    return here / "target" / "fmu" / DEFAULT_ARCHIVES[0]


class _Reader:
    def __init__(self, path, lines):
        self.path, self.lines, self.problems = path, lines, []

    def bad(self, key: tuple, msg: str) -> None:
        self.problems.append((".".join(str(k) for k in key if not isinstance(k, int)) if key else "",
                              find_line(self.lines, key), msg))

    def unknown(self, table: dict, allowed: set, where: tuple) -> None:
        for k in table:
            if k not in allowed:
                self.bad((*where, k), f"unknown key (allowed here: {', '.join(sorted(allowed))})")

    def number(self, table, key, where, default=None, *, positive=False, minimum=None, integer=False):
        if key not in table:
            if default is None:
                self.bad((*where, key), "missing")
            return default
        v = table[key]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
            self.bad((*where, key), f"must be {'an integer' if integer else 'a number'}, got {v!r}")
            return default
        if not math.isfinite(v) or (positive and v <= 0) or (minimum is not None and v < minimum):
            what = "a positive number" if positive else f"at least {minimum}" if minimum is not None else "finite"
            self.bad((*where, key), f"must be {what}, got {v!r}")
            return default
        return v

    def numbers(self, table, key, where, default, *, positive=False, allow_inf=False) -> list[float]:
        if key not in table:
            return default
        v = table[key]
        if not isinstance(v, list):
            v = [v]
        if not v:
            self.bad((*where, key), "empty list")
            return default
        out = []
        for x in v:
            ok = isinstance(x, (int, float)) and not isinstance(x, bool) and not math.isnan(x)
            ok = ok and (allow_inf and x == math.inf or math.isfinite(x)) and (not positive or x > 0)
            if not ok:
                self.bad((*where, key), f"{x!r} is not {'a positive' if positive else 'a'} number"
                         + (" (or inf)" if allow_inf else ""))
                return default
            out.append(float(x))
        if len(set(out)) != len(out):
            self.bad((*where, key), f"repeated values in {v}")
        return out


def load(path: Path | str) -> Spec:
    """Reads and checks the spec (everything that needs no FMU); raises SpecError."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(path, [("", None, f"cannot read the spec: {e.strerror}")]) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError(path, [("", getattr(e, "lineno", None), f"not valid TOML: {e}")]) from None
    lines = key_lines(text)
    r = _Reader(path, lines)
    r.unknown(data, TOP_KEYS, ())

    fmu = data.get("fmu")
    if fmu is None:
        fmu_path = default_fmu()
    elif not isinstance(fmu, str) or not fmu:
        r.bad(("fmu",), f"must be a path, got {fmu!r}")
        fmu_path = Path()
    else:
        fmu_path = (path.parent / fmu).resolve() if not Path(fmu).is_absolute() else Path(fmu)
    duration = r.number(data, "duration", (), positive=True)
    transient = r.number(data, "transient", (), 0.0, minimum=0.0)
    fs = r.number(data, "sample_rate", (), 51200.0, positive=True)
    repetitions = r.number(data, "repetitions", (), 1, integer=True, minimum=1)
    seed = r.number(data, "seed", (), 0, integer=True, minimum=0)
    if duration and fs and round(duration * fs) < 2:
        r.bad(("duration",), f"{duration} s at {fs} Hz is fewer than 2 samples")
    outputs = data.get("outputs", ["sensor.a_y"])
    if (not isinstance(outputs, list) or not outputs or not all(isinstance(o, str) for o in outputs)
            or len(set(outputs)) != len(outputs)):
        r.bad(("outputs",), f"must be a non-empty list of distinct output names, got {outputs!r}")
        outputs = ["sensor.a_y"]

    factors = data.get("factors", {})
    if not isinstance(factors, dict):
        r.bad(("factors",), "must be a table")
        factors = {}
    r.unknown(factors, FACTOR_KEYS, ("factors",))
    f = ("factors",)
    custom = read_custom(r, factors.get("custom", []))
    levels = factors.get("level", [] if custom else list(PITTING_LEVELS))
    if isinstance(levels, str):
        levels = [levels]
    if not isinstance(levels, list) or not all(isinstance(x, str) for x in levels):
        r.bad((*f, "level"), f"must be a list of level names, got {levels!r}")
        levels = []
    for lv in levels:
        if lv not in PITTING_LEVELS:
            r.bad((*f, "level"), f"unknown level {lv!r} (known: {', '.join(PITTING_LEVELS)})")
    if len(set(levels)) != len(levels):
        r.bad((*f, "level"), f"repeated levels in {levels}")
    if not levels and not custom:
        r.bad((*f, "level"), "no level and no custom layout: nothing to run")
    speeds = r.numbers(factors, "speed_rpm", f, [1800.0], positive=True)
    torques = r.numbers(factors, "torque", f, [20.0])
    snrs = r.numbers(factors, "snr_db", f, [math.inf], allow_inf=True)
    sampling, variants = read_pits(r, factors.get("pits", {}), seed or 0)

    parameters = data.get("parameters", {})
    if not isinstance(parameters, dict):
        r.bad(("parameters",), "must be a table of FMU start values")
        parameters = {}
    for k, v in parameters.items():
        if not isinstance(v, (bool, int, float, str)):
            r.bad(("parameters", k), f"must be a number, a boolean or a string, got {v!r}")

    if r.problems:
        raise SpecError(path, r.problems)
    return Spec(path=path, text=text, fmu=fmu_path, duration=float(duration), transient=float(transient),
                sample_rate=float(fs), outputs=list(outputs), repetitions=int(repetitions), seed=int(seed),
                levels=levels, speed_rpm=speeds, torque=torques, snr_db=snrs, pit_variants=variants,
                pit_sampling=sampling, custom=custom, parameters=dict(parameters), lines=lines)


def read_custom(r: _Reader, custom) -> list[dict]:
    if isinstance(custom, dict):
        custom = [custom]
    if not isinstance(custom, list):
        r.bad(("factors", "custom"), "must be an array of tables [[factors.custom]]")
        return []
    out, names = [], set()
    for i, c in enumerate(custom):
        where = ("factors", "custom", i)
        if not isinstance(c, dict):
            r.bad(where, "must be a table with `name` and `pits`")
            continue
        r.unknown(c, CUSTOM_KEYS, where)
        name, pits = c.get("name"), c.get("pits")
        if not isinstance(name, str) or not name.strip():
            r.bad((*where, "name"), "missing or empty")
            continue
        if name in names or name in PITTING_LEVELS:
            r.bad((*where, "name"), f"{name!r} is already a layout's name")
        names.add(name)
        if not isinstance(pits, str) or not pits.strip():
            r.bad((*where, "pits"), "missing or empty: 'u,z,a,b,depth; ...' in mm")
            continue
        for j, entry in enumerate(pits.split(";")):
            fields = [x.strip() for x in entry.split(",")]
            try:
                ok = len(fields) == 5 and all(math.isfinite(float(x)) for x in fields)
            except ValueError:
                ok = False
            if not ok:
                r.bad((*where, "pits"), f"pit {j} {entry.strip()!r} is not five numbers u,z,a,b,depth (mm)")
        out.append({"name": name, "pits": pits, "index": i})
    return out


def read_pits(r: _Reader, pits, seed: int) -> tuple[str, list[dict]]:
    where = ("factors", "pits")
    if not isinstance(pits, dict):
        r.bad(where, "must be a table")
        return "grid", [{}]
    r.unknown(pits, PITS_KEYS, where)
    sampling = pits.get("sampling", "grid")
    if sampling not in ("grid", "random"):
        r.bad((*where, "sampling"), f"must be \"grid\" or \"random\", got {sampling!r}")
        return "grid", [{}]
    if sampling == "grid" and "draws" in pits:
        r.bad((*where, "draws"), "only for sampling = \"random\"")
    axes: dict[str, list[float] | tuple[float, float]] = {}
    for k in PIT_KEYS:
        if k not in pits:
            continue
        v = pits[k]
        key = (*where, k)
        if isinstance(v, list):
            vals = r.numbers(pits, k, where, None, positive=True)
            if vals is None:
                continue
            if sampling == "random":
                r.bad(key, "random sampling draws from a range {min = …, max = …}, not a list")
                continue
            axes[k] = vals
        elif isinstance(v, dict):
            allowed = {"min", "max", "steps"} if sampling == "grid" else {"min", "max"}
            r.unknown(v, allowed, key)
            lo = r.number(v, "min", key)
            hi = r.number(v, "max", key)
            if lo is None or hi is None:
                continue
            if lo <= 0:
                r.bad((*key, "min"), f"pit sizes are positive, got {lo!r}")
                continue
            if hi <= lo:
                r.bad(key, f"empty or inverted range: min = {lo!r}, max = {hi!r}")
                continue
            if sampling == "grid":
                steps = r.number(v, "steps", key, integer=True, minimum=2)
                if steps is None:
                    continue
                axes[k] = [float(x) for x in np.linspace(lo, hi, steps)]
            else:
                axes[k] = (float(lo), float(hi))
        else:
            r.bad(key, f"must be a list of values or a range {{min, max{', steps' if sampling == 'grid' else ''}}} in mm, got {v!r}")
    if sampling == "grid":
        keys = list(axes)
        return sampling, [dict(zip(keys, combo)) for combo in itertools.product(*(axes[k] for k in keys))]
    draws = r.number(pits, "draws", where, integer=True, minimum=1)
    if not any(k in pits for k in PIT_KEYS):
        r.bad(where, "random sampling needs at least one range of u, a, b or depth")
    if draws is None or not axes:
        return sampling, [{}]
    rng = np.random.default_rng([seed, 0x5049])
    return sampling, [{k: float(rng.uniform(*axes[k])) for k in axes} for _ in range(draws)]


# ---------------------------------------------------------------------------------------------


def _digest(obj) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, allow_nan=True).encode()).hexdigest()


def cases(spec: Spec, defaults: dict, fmu_sha256: str) -> list[Case]:
    """Every case of the sweep in a fixed order, with its noise seed and content hash.

    `defaults` are the FMU's start values (for the labels of pit sizes that are not varied and
    for the teeth that set the gear's balancing torque)."""
    z1 = spec.parameters.get("pinion.teeth", defaults["pinion.teeth"])
    z2 = spec.parameters.get("gear.teeth", defaults["gear.teeth"])
    out: list[Case] = []

    def add(level, layout, pits_mm, custom_pits, values):
        for rpm, torque, snr, rep in itertools.product(spec.speed_rpm, spec.torque, spec.snr_db,
                                                       range(spec.repetitions)):
            v = dict(spec.parameters)
            v.update(values)
            v["pinion.w_start"] = rpm * 2 * math.pi / 60
            v["pinion.tau"] = float(torque)
            v["gear.tau"] = -float(torque) * z2 / z1
            c = Case(index=len(out), level=level, layout=layout, pits_mm=pits_mm, custom_pits=custom_pits,
                     speed_rpm=rpm, torque=float(torque), snr_db=snr, repetition=rep, values=v)
            c.noise_seed = int(_digest({"seed": spec.seed, "values": v, "snr_db": snr, "repetition": rep})[:15], 16)
            c.hash = _digest({"format": CASE_FORMAT, "fmu_sha256": fmu_sha256, "values": v,
                              "sample_rate": spec.sample_rate, "transient": spec.transient,
                              "duration": spec.duration, "outputs": spec.outputs, "snr_db": snr,
                              "noise_seed": c.noise_seed})
            out.append(c)

    nan = {k: math.nan for k in PIT_KEYS}
    for level in spec.levels:
        if level == "healthy":
            add(level, level, nan, "", {"pitting.level": 0})
            continue
        for variant in spec.pit_variants:
            pits = {k: variant.get(k, defaults[f"pitting.{k}"] * 1000) for k in PIT_KEYS}
            values = {"pitting.level": PITTING_LEVELS[level], **{f"pitting.{k}": x / 1000 for k, x in variant.items()}}
            add(level, level, pits, "", values)
    for c in spec.custom:
        add("custom", c["name"], nan, c["pits"], {"pitting.custom": c["pits"]})
    return out


def check_against_fmu(spec: Spec, md, initialize, block_outputs: list[str] | None = None) -> None:
    """The checks that need the FMU: outputs and parameters it has, and every layout the sweep
    will cut fits the tooth (the FMU's own initialization decides, through `initialize`, which
    raises with the FMU's message). Preset pits are tried at every corner of their ranges.
    `block_outputs`: the outputs an FMI 3.0 archive hands over in blocks (None for FMI 2.0)."""
    r = _Reader(spec.path, spec.lines)
    variables = {v.name: v for v in md.modelVariables}
    for o in spec.outputs:
        v = variables.get(o)
        if v is None or v.causality != "output" or v.type not in ("Real", "Float64") or getattr(v, "dimensions", None):
            r.bad(("outputs",), f"{o!r} is not a Real output of the FMU")
        elif block_outputs is not None and o not in block_outputs:
            r.bad(("outputs",), f"{o!r} has no block array in the FMI 3.0 archive (block outputs: "
                  f"{', '.join(block_outputs)}); record it from the FMI 2.0 archive (`fmu = "
                  f"\"…/PittedGearPair.fmu\"`), one doStep per sample")
    for k, value in spec.parameters.items():
        v = variables.get(k)
        if v is None or v.causality not in ("parameter", "input"):
            r.bad(("parameters", k), "not a parameter or input of the FMU")
        elif (v.type == "String") != isinstance(value, str):
            r.bad(("parameters", k), f"the FMU's {k} is of type {v.type}, got {value!r}")
        elif k.startswith("pitting.") or k in ("pinion.w_start", "pinion.tau", "gear.tau"):
            r.bad(("parameters", k), "set by the factors of the sweep")
    if r.problems:
        raise SpecError(spec.path, r.problems)
    base = {k: v for k, v in spec.parameters.items()}
    for level in spec.levels:
        if level == "healthy":
            continue
        corners = {tuple(sorted(v.items())) for v in _corners(spec.pit_variants)}
        for corner in sorted(corners):
            values = {**base, "pitting.level": PITTING_LEVELS[level],
                      **{f"pitting.{k}": x / 1000 for k, x in corner}}
            try:
                initialize(values)
            except Exception as e:
                key = ("factors", "pits", corner[0][0]) if corner else ("factors", "level")
                sizes = ", ".join(f"{k} = {x:g} mm" for k, x in corner) or "the FMU's default pit sizes"
                r.bad(key, f"{level} pits with {sizes} do not fit the tooth: {e}")
                break
    for c in spec.custom:
        try:
            initialize({**base, "pitting.custom": c["pits"]})
        except Exception as e:
            r.bad(("factors", "custom", c["index"], "pits"), f"layout {c['name']!r} does not fit the tooth: {e}")
    if not r.problems and spec.parameters:
        try:
            initialize(base)
        except Exception as e:
            r.bad(("parameters",), f"the FMU refuses these start values: {e}")
    if r.problems:
        raise SpecError(spec.path, r.problems)


def _corners(variants: list[dict]) -> list[dict]:
    """Every corner of the box the pit sizes span: each varied key at its smallest or largest
    size, in all combinations (at most 2^4). Whether a pit fits the tooth changes one way along
    each size (a lower centre or a taller pit reaches lower, a higher or taller one higher, a
    wider one nearer the face edges, a deeper one further into the tooth), so a box whose
    corners fit holds no pit that does not; the two corners with all sizes smallest or all
    largest are not enough (a low centre with a tall pit reaches below the active flank when
    neither does)."""
    if not variants or not variants[0]:
        return [{}]
    keys = list(variants[0])
    ends = [sorted({min(v[k] for v in variants), max(v[k] for v in variants)}) for k in keys]
    return [dict(zip(keys, corner)) for corner in itertools.product(*ends)]
