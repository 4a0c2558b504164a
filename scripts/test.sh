#!/usr/bin/env bash
# The README's test command: everything CI checks, from a fresh clone on a machine that has only
# the Rust toolchain and python3. Builds and packs the FMU, then runs the fmpy suite against the
# packed archive in a virtual environment this script creates itself.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }
fail() { printf '\ntest.sh: FAILED: %s\n' "$*" >&2; exit 1; }

FMU=target/fmu/PittedGearPair.fmu
VENV=target/venv
REQUIREMENTS=tests/fmpy/requirements.txt

step "rustfmt"
cargo fmt --all -- --check || fail "rustfmt (run cargo fmt --all)"

step "clippy"
cargo clippy --workspace --all-targets -- -D warnings || fail "clippy"

step "cargo test"
cargo test --workspace || fail "cargo test"

step "pack the FMU ($FMU)"
cargo run --release -p fmu-build || fail "fmu-build"
[[ -f $FMU ]] || fail "fmu-build did not write $FMU"

# The TVMS equality test compares the FMU with this example's output; build it here so the
# test itself only runs it.
step "build the tvms example"
cargo build --release --example tvms || fail "cargo build --example tvms"

# The venv is reused as long as the requirements file and the interpreter are unchanged; the
# stamp is written only after a complete install, so an interrupted install is redone.
step "python environment ($VENV)"
stamp="$( { sha256sum "$REQUIREMENTS"; python3 --version; } | sha256sum | cut -d' ' -f1)"
if [[ ! -x $VENV/bin/python || "$(cat "$VENV/.requirements-stamp" 2>/dev/null)" != "$stamp" ]]; then
    rm -rf "$VENV"
    python3 -m venv "$VENV" || fail "python3 -m venv (on Debian: apt-get install python3-venv)"
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r "$REQUIREMENTS" \
        || fail "pip install -r $REQUIREMENTS"
    echo "$stamp" > "$VENV/.requirements-stamp"
else
    echo "reusing $VENV (requirements unchanged)"
fi

step "fmpy suite (tests/fmpy) against $FMU"
rc=0
PGP_FMU="$PWD/$FMU" PGP_TVMS_EXAMPLE="$PWD/target/release/examples/tvms" \
    "$VENV/bin/python" -m pytest tests/fmpy || rc=$?
case $rc in
    0) ;;
    5) fail "pytest collected no tests in tests/fmpy" ;;
    *) fail "fmpy suite (pytest exit code $rc)" ;;
esac

printf '\ntest.sh: OK: rustfmt, clippy, cargo test, FMU packed (%s), fmpy suite passed\n' "$FMU"
