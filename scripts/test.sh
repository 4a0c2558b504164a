#!/usr/bin/env bash
# The README's test command: everything CI checks, from a fresh clone on a machine that has only
# the Rust toolchain and python3. Builds and packs the FMU, then runs the fmpy suite against the
# packed archive in a virtual environment this script creates itself.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }
fail() { printf '\ntest.sh: FAILED: %s\n' "$*" >&2; exit 1; }

FMU=target/fmu/PittedGearPair.fmu

step "rustfmt"
cargo fmt --all -- --check || fail "rustfmt (run cargo fmt --all)"

step "clippy"
cargo clippy --workspace --all-targets -- -D warnings || fail "clippy"

# `cargo test` links the library only as an rlib, but tests/fmu_dlopen.rs dlopens the cdylib
# target/debug/libpitted_gear_pair.so; build it first, in the test profile so cargo test
# reuses the compiled crate (on a fresh clone the file would otherwise not exist).
step "cdylib for the dlopen test"
cargo build --profile test -p pitted-gear-pair --lib || fail "cargo build --profile test --lib"

step "cargo test"
cargo test --workspace || fail "cargo test"

# ---- platforms: everything from here on uses the shipped binaries -------------------------
# Installs the cross tools, builds linux64 (glibc 2.17), win64 and aarch64-linux binaries of the
# three FMUs, packs $FMU, DcMotor.fmu, Load.fmu and Drivetrain.ssp with all of them (each binary
# checked: exports, libraries, glibc), and runs the C host of tests/c-host on every binary.
step "every platform: cross builds, checked packing, C host under wine and qemu (scripts/platforms.sh)"
bash scripts/platforms.sh || fail "platforms (scripts/platforms.sh)"
[[ -f $FMU ]] || fail "scripts/platforms.sh did not write $FMU"
SHIPPED_SO=target/platforms/linux64/libpitted_gear_pair.so

# The C-API and robustness tests again, on the binary users get (tests/shipped/mod.rs loads
# $PGP_CDYLIB instead of the in-process functions); tests/fmu_alloc.rs counts this process's
# allocations, so it cannot see the shipped binary's (valgrind below covers that binary).
step "the shipped linux64 binary through dlopen: C-API, robustness and snapshot tests (PGP_CDYLIB)"
PGP_CDYLIB="$PWD/$SHIPPED_SO" cargo test -p pitted-gear-pair --test fmu_dlopen --test fmu_capi \
    --test robustness_fuzz --test robustness_load --test robustness_params --test robustness_rss \
    --test robustness_state --test snapshot_versions \
    || fail "C-API and robustness tests on $SHIPPED_SO"
# The same for FMI 3.0: the misuse table and the C-API tests on the shipped FMI 3.0 binary
# (tests/fmi3_support/ loads $PGP_CDYLIB_FMI3; a file that does not load fails them).
SHIPPED_SO_FMI3=target/platforms/linux64/libpitted_gear_pair_fmi3.so
step "the shipped linux64 FMI 3.0 binary through dlopen: misuse table and C-API tests (PGP_CDYLIB_FMI3)"
PGP_CDYLIB_FMI3="$PWD/$SHIPPED_SO_FMI3" cargo test -p pitted-gear-pair --test fmi3_misuse --test fmi3_capi \
    || fail "FMI 3.0 misuse and C-API tests on $SHIPPED_SO_FMI3"
# ---- end of platforms -----------------------------------------------------------------------

step "valgrind memcheck of the shipped FMU binary (scripts/valgrind.sh)"
bash scripts/valgrind.sh "$SHIPPED_SO" || fail "valgrind memcheck"

# ---- FMI 3.0: begin -------------------------------------------------------------------------
# scripts/platforms.sh packed target/fmu/PittedGearPair-fmi3.fmu beside $FMU (the fmpy suite's
# tests/fmpy/test_fmi3.py runs it); here its shipped binary goes under valgrind.
[[ -f target/fmu/PittedGearPair-fmi3.fmu ]] || fail "scripts/platforms.sh did not write target/fmu/PittedGearPair-fmi3.fmu"
step "valgrind memcheck of the shipped FMI 3.0 binary (examples/valgrind_host_fmi3.rs)"
bash scripts/valgrind.sh target/platforms/linux64/libpitted_gear_pair_fmi3.so valgrind_host_fmi3 \
    || fail "valgrind memcheck (FMI 3.0)"
# ---- FMI 3.0: end ---------------------------------------------------------------------------

# The TVMS equality test compares the FMU with the tvms example's output and the report test
# runs the report generator, which uses it and report_facts; build them here so the tests only
# run them.
step "build the tvms and report_facts examples"
cargo build --release --example tvms --example report_facts || fail "cargo build --example tvms --example report_facts"

# ecospy loads Debian's oneTBB runtime; install it where it is missing (as root, or via sudo).
step "Debian packages for the engine suite (libtbb12)"
if ! ldconfig -p | grep -q 'libtbb\.so\.12'; then
    SUDO=""; [[ $(id -u) -eq 0 ]] || SUDO=sudo
    { $SUDO apt-get update -qq && $SUDO apt-get install -y -qq libtbb12; } || fail "apt-get install libtbb12"
fi

step "python environment (scripts/venv.sh)"
PYTHON="$(bash scripts/venv.sh)" || fail "python environment (scripts/venv.sh)"

step "fmpy suite (tests/fmpy) against $FMU"
rc=0
PGP_FMU="$PWD/$FMU" PGP_TVMS_EXAMPLE="$PWD/target/release/examples/tvms" \
    "$PYTHON" -m pytest tests/fmpy || rc=$?
case $rc in
    0) ;;
    5) fail "pytest collected no tests in tests/fmpy" ;;
    *) fail "fmpy suite (pytest exit code $rc)" ;;
esac

# --- sweeps: begin (the pittedgear package's dataset sweeps, tests/sweeps) ---
# A small sweep on a local Dask cluster of two processes and through --scheduler on a dask
# scheduler + two dask workers the tests start on 127.0.0.1 (and stop): stored signals bit for
# bit equal to direct runs, labels, resume, a killed worker, a failed case, bad specs.
step "sweep tests (tests/sweeps): pittedgear sweep on a local cluster and on a dask scheduler"
PGP_FMU="$PWD/$FMU" "$PYTHON" -m pytest tests/sweeps \
    || fail "sweep tests (pytest exit code $?; 5: no tests collected in tests/sweeps)"
# --- sweeps: end ---

step "engine suite (tests/engines): libcosim and Ecos against fmpy"
rc=0
PGP_FMU_DIR="$PWD/target/fmu" "$PYTHON" -m pytest tests/engines || rc=$?
case $rc in
    0) ;;
    5) fail "pytest collected no tests in tests/engines" ;;
    *) fail "engine suite (pytest exit code $rc)" ;;
esac

# --- fuzzing: begin (scripts/fuzz.sh; fuzz/ is a crate outside the workspace) ---
# Every fuzz target for a fixed number of inputs with a fixed seed (scripts/fuzz.sh check: the
# same inputs on every machine, so a pass here is a pass in CI), under AddressSanitizer +
# LeakSanitizer where the toolchain ships the runtime (fuzz.sh says which ran); fails on a
# crash, a leak report or an input taking over 1 s.
step "fuzz targets, a fixed set of inputs each (scripts/fuzz.sh check)"
bash scripts/fuzz.sh check || fail "fuzzing (scripts/fuzz.sh)"
# --- fuzzing: end ---

printf '\ntest.sh: OK: rustfmt, clippy, cargo test, FMUs packed and checked for linux64, win64 and aarch64-linux (%s), C host on every platform, fmpy and engine suites passed, fuzz targets clean\n' "$FMU"
