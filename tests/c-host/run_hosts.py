"""Runs the plain-C hosts (tests/c-host/fmu_host.c for FMI 2.0 archives, fmu_host3.c for
FMI 3.0 ones) on every binary of every packed FMU and compares the outputs with the native
x86_64 Linux run: linux64 (FMI 3.0: x86_64-linux) natively, win64 (x86_64-windows) under wine,
aarch64-linux under qemu-user. Standard library only, so it runs with any python3.

    python3 tests/c-host/run_hosts.py --fmu target/fmu/PittedGearPair.fmu ... \
        --hosts target/platforms/host --work target/platforms/runs [--cargo-build-dir target/release]

An FMI 3.0 archive is driven in sample blocks: every scalar Float64 output, every Float64
array output (element by element) and the Int32 block.count after each block step.
Linux binaries must agree with the x86_64 Linux run bit for bit (the same IEEE arithmetic and
the same glibc libm at run time); the Windows binary uses the MinGW C runtime's maths library
instead, so each of its outputs must agree to 1e-9 of that output's largest magnitude in the
run (an array's elements share one magnitude). With
--cargo-build-dir the binary of this machine's `cargo build --release` is run too and must
agree bit for bit with the shipped linux64 binary. Before any comparison counts, the comparison
itself is shown to fail on a copy of the reference with one bit flipped. Exits non-zero when a
host fails, a comparison fails, or a tool is missing. Writes a Markdown table of the results
(with the facts fmu-build recorded about each binary) to <work>/table.md.
"""

import argparse
import os
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

WIN64_TOLERANCE = 1e-9
PITTING_SEVERE = 3


def read_outputs(path):
    """{(step, key): (bits, value)} from the host's output file; key is the value reference,
    or "vr:index" for an array element."""
    rows = {}
    for line in Path(path).read_text().splitlines():
        step, key, bits, _ = line.split()
        # The value from its bits: C runtimes spell NaN differently.
        value = struct.unpack("<d", struct.pack("<Q", int(bits, 16)))[0]
        rows[(int(step), key)] = (bits, value)
    return rows


def variable(key):
    """The value reference a row belongs to (array elements share their array's)."""
    return key.split(":")[0]


def compare(reference, candidate, tolerance):
    """None when they agree (bitwise if tolerance is None), else the first disagreement."""
    if reference.keys() != candidate.keys():
        return f"different rows: {len(reference)} against {len(candidate)}"
    if not reference:
        return "no rows"
    if tolerance is None:
        for key in sorted(reference):
            if reference[key][0] != candidate[key][0]:
                return (
                    f"step {key[0]} vr {key[1]}: {reference[key][1]!r} against "
                    f"{candidate[key][1]!r} (bits {reference[key][0]} against {candidate[key][0]})"
                )
        return None
    scale = scales(reference)
    worst = (0.0, None)
    for key, (_, ref) in reference.items():
        err = differs(candidate[key][1], ref, scale[variable(key[1])])
        if not err <= worst[0]:
            worst = (err, key)
    if worst[0] > tolerance or worst[0] != worst[0]:
        key = worst[1]
        return (
            f"step {key[0]} vr {key[1]}: {reference[key][1]!r} against {candidate[key][1]!r}, "
            f"{worst[0]:.3g} of the output's range > {tolerance:g}"
        )
    return None


def scales(reference):
    """The largest magnitude of each variable in the run (NaN padding of arrays ignored)."""
    scale = {}
    for (_, key), (_, value) in reference.items():
        vr = variable(key)
        if value == value:
            scale[vr] = max(scale.get(vr, 0.0), abs(value))
        else:
            scale.setdefault(vr, 0.0)
    return scale


def differs(a, b, scale):
    """Relative difference; NaN against NaN (an array's unused tail) counts as agreement."""
    if a != a and b != b:
        return 0.0
    return abs(a - b) / (scale or 1.0)


def worst_relative(reference, candidate):
    scale = scales(reference)
    return max(
        differs(candidate[k][1], v, scale[variable(k[1])]) for k, (_, v) in reference.items()
    )


def flip_last_bit(src, dst):
    lines = Path(src).read_text().splitlines()
    step, vr, bits, value = lines[len(lines) // 2].split()
    flipped = format(int(bits, 16) ^ 1, "016x")
    lines[len(lines) // 2] = f"{step} {vr} {flipped} {value}"
    Path(dst).write_text("\n".join(lines) + "\n")


def fmi2_host_args(md):
    """fmu_host arguments: every Real output, and the severe pitting level."""
    host_args = []
    for v in md.iter("ScalarVariable"):
        if v.get("causality") == "output" and v.find("Real") is not None:
            host_args += ["--out", v.get("valueReference")]
        if v.get("name") == "pitting.level":
            host_args += ["--int", f"{v.get('valueReference')}={PITTING_SEVERE}"]
    return host_args


def fmi3_host_args(md):
    """fmu_host3 arguments: every Float64 output (arrays, sized by their structural
    parameter's start, element by element), block.count, and the severe pitting level."""
    host_args = []
    for v in md.find("ModelVariables"):
        vr, name = v.get("valueReference"), v.get("name")
        if v.tag == "Float64" and v.get("causality") == "output":
            host_args += ["--array" if v.find("Dimension") is not None else "--out", vr]
        elif v.tag == "Int32" and v.get("causality") == "output" and name == "block.count":
            host_args += ["--count", vr]
        elif v.tag == "Int32" and name == "pitting.level":
            host_args += ["--int", f"{vr}={PITTING_SEVERE}"]
        elif v.tag == "UInt64" and name == "block.length":
            host_args += ["--length", v.get("start")]
    return host_args


def win_path(path):
    return "Z:" + str(Path(path).resolve()).replace("/", "\\")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--fmu", action="append", required=True)
    ap.add_argument("--hosts", required=True, type=Path)
    ap.add_argument("--work", required=True, type=Path)
    ap.add_argument("--cargo-build-dir", type=Path)
    ap.add_argument("--facts", type=Path, help="directory with fmu-build's <folder>/<lib>.facts")
    ap.add_argument("--build-seconds", type=Path, help="directory with <folder>/build-seconds")
    args = ap.parse_args()

    for tool in ("wine", "qemu-aarch64"):
        if shutil.which(tool) is None:
            sys.exit(f"run_hosts.py: {tool} is missing (scripts/platforms.sh installs it)")

    env = dict(os.environ)
    env.setdefault("WINEPREFIX", str((args.work / "wineprefix").resolve()))
    env.setdefault("WINEDEBUG", "-all")
    env["WINEDLLOVERRIDES"] = "mscoree,mshtml="  # no Mono/Gecko installer dialogs

    failures = []
    table = []
    for fmu in map(Path, args.fmu):
        with zipfile.ZipFile(fmu) as z:
            md = ET.fromstring(z.read("modelDescription.xml"))
            unzipped = args.work / fmu.stem
            shutil.rmtree(unzipped, ignore_errors=True)
            z.extractall(unzipped)
        fmi3 = md.get("fmiVersion", "").startswith("3.")
        label = fmu.stem
        ident = md.find("CoSimulation").get("modelIdentifier")
        if fmi3:
            identity, host, host_args = md.get("instantiationToken"), "fmu_host3", fmi3_host_args(md)
            folders = {"linux64": "x86_64-linux", "aarch64-linux": "aarch64-linux", "win64": "x86_64-windows"}
            lib = {"PittedGearPair": "pitted_gear_pair_fmi3"}.get(ident)
        else:
            identity, host, host_args = md.get("guid"), "fmu_host", fmi2_host_args(md)
            folders = {"linux64": "linux64", "aarch64-linux": "aarch64-linux", "win64": "win64"}
            lib = {"PittedGearPair": "pitted_gear_pair", "DcMotor": "dc_motor_fmu", "Load": "load_fmu"}.get(ident)
        binaries = unzipped / "binaries"
        runs = {
            "linux64": [str(args.hosts / f"{host}-linux64"), str(binaries / folders["linux64"] / f"{ident}.so")],
            "aarch64-linux": [
                "qemu-aarch64", "-L", "/usr/aarch64-linux-gnu",
                str(args.hosts / f"{host}-aarch64-linux"),
                str(binaries / folders["aarch64-linux"] / f"{ident}.so"),
            ],
            "win64": [
                "wine", str(args.hosts / f"{host}-win64.exe"),
                win_path(binaries / folders["win64"] / f"{ident}.dll"),
            ],
        }
        # This machine's own cargo build of the FMI 2.0 binaries (the FMI 3.0 one is built on
        # its own by fmu-build, so target/release may hold a development build with both sets).
        if args.cargo_build_dir and lib and not fmi3:
            so = args.cargo_build_dir / f"lib{lib}.so"
            if so.is_file():
                runs["linux64 (cargo build)"] = [str(args.hosts / "fmu_host-linux64"), str(so)]
        outputs = {}
        results = {}
        for name, cmd in runs.items():
            out = args.work / f"{label}-{name.split()[0]}{'-cargo' if 'cargo' in name else ''}.txt"
            host_out = win_path(out) if name == "win64" else str(out)
            proc = subprocess.run(
                cmd + [identity, host_out] + host_args, env=env, capture_output=True, text=True,
                timeout=900,
            )
            if proc.returncode != 0:
                msg = f"{label} {name}: host exit {proc.returncode}: {proc.stderr.strip()[-2000:]}"
                failures.append(msg)
                results[name] = f"FAILED (exit {proc.returncode})"
                print(msg, file=sys.stderr)
                continue
            print(proc.stdout.strip())
            outputs[name] = read_outputs(out)
        reference = outputs.get("linux64")
        ref_file = args.work / f"{label}-linux64.txt"
        if reference is not None:
            # The comparison must be able to fail: one flipped bit in the reference copy.
            flipped = args.work / f"{label}-linux64-flipped.txt"
            flip_last_bit(ref_file, flipped)
            bad = read_outputs(flipped)
            if compare(reference, bad, None) is None:
                failures.append(f"{label}: the bitwise comparison missed a flipped bit")
            results["linux64"] = f"OK, reference ({len(reference)} values)"
        for name, rows in outputs.items():
            if name == "linux64" or reference is None:
                continue
            tolerance = WIN64_TOLERANCE if name == "win64" else None
            verdict = compare(reference, rows, tolerance)
            if verdict:
                failures.append(f"{label} {name} against linux64: {verdict}")
                results[name] = f"FAILED: {verdict}"
            elif tolerance is None:
                results[name] = "OK, bit-identical to linux64"
            else:
                worst = worst_relative(reference, rows)
                results[name] = (
                    f"OK, bit-identical to linux64 (limit {tolerance:g})"
                    if compare(reference, rows, None) is None else
                    f"OK, within {worst:.1e} of linux64 (limit {tolerance:g})"
                )
        for name in runs:
            folder = name.split()[0]
            facts = {}
            if args.facts and "cargo" not in name and lib:
                built = f"{lib}.dll" if folder == "win64" else f"lib{lib}.so"
                f = args.facts / folder / f"{built}.facts"
                if f.is_file():
                    for line in f.read_text().splitlines():
                        k, _, v = line.partition("=")
                        facts[k] = v
            seconds = ""
            # build-seconds times the FMI 2.0 builds of a platform folder, not the FMI 3.0 one.
            if args.build_seconds and "cargo" not in name and not fmi3:
                s = args.build_seconds / folder / "build-seconds"
                if s.is_file():
                    seconds = s.read_text().strip()
            table.append(
                f"| {label} | {name if not fmi3 else f'{name} ({folders[folder]})'} | {facts.get('size_bytes', '')} | {facts.get('exports', '')} | "
                f"{facts.get('libraries', '')} | {facts.get('highest_glibc', '')} | "
                f"{results.get(name, 'not run')} | {seconds} |"
            )
    header = (
        "| FMU | platform | size, bytes | exports | libraries | highest GLIBC | C host | "
        "build time, s (three FMUs) |\n|---|---|---|---|---|---|---|---|\n"
    )
    (args.work / "table.md").write_text(header + "\n".join(table) + "\n")
    print(header + "\n".join(table))
    if failures:
        print("\nrun_hosts.py: FAILED:\n  " + "\n  ".join(failures), file=sys.stderr)
        sys.exit(1)
    print(f"\nrun_hosts.py: OK: {len(args.fmu)} FMUs on x86_64 Linux, Windows (wine), aarch64 Linux (qemu)")


if __name__ == "__main__":
    main()
