#!/usr/bin/env bash
# The README's main command: reproduces the target paper with this model and writes
# out/report/ (report.md, report.html with the figures inline, the PNG figures, results.json).
# Builds the FMU and the TVMS examples (cargo reuses an earlier build), creates the Python
# environment once (scripts/venv.sh), then runs the generator tools/report/report.py, which
# prints one progress line per stage and a summary table at the end.
# Extra arguments go to the generator, e.g. `bash scripts/report.sh --duration 1` for a quick
# look or `--depth 0.3` for other pits (see `tools/report/report.py --help`).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '==> %s\n' "$*"; }
fail() { printf 'report.sh: FAILED: %s\n' "$*" >&2; exit 1; }
start=$SECONDS

step "build: FMU (cargo run --release -p fmu-build) and the tvms, report_facts examples"
cargo build --release --quiet --example tvms --example report_facts || fail "cargo build --examples"
cargo run --release --quiet -p fmu-build || fail "fmu-build (packing target/fmu/PittedGearPair.fmu)"

step "python environment (scripts/venv.sh)"
PYTHON="$(bash scripts/venv.sh)" || fail "python environment (scripts/venv.sh)"

step "report generator (tools/report/report.py)"
"$PYTHON" tools/report/report.py --out out/report "$@" || fail "report generator"
printf 'report.sh: OK in %d s: open out/report/report.html\n' $((SECONDS - start))
