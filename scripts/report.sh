#!/usr/bin/env bash
# The README's main command: reproduces the target paper with this model and writes
# out/report/ (report.md, report.html with the figures inline, the PNG figures, results.json).
# Builds the FMU and the TVMS examples (a rerun reuses both builds), creates the Python
# environment once (scripts/venv.sh), then runs the generator tools/report/report.py, which
# prints one progress line per stage and a summary table at the end.
# Extra arguments go to the generator, e.g. `bash scripts/report.sh --duration 1` for a quick
# look or `--depth 0.3` for other pits (see `tools/report/report.py --help`).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '==> %s\n' "$*"; }
fail() { printf 'report.sh: FAILED: %s\n' "$*" >&2; exit 1; }
start=$SECONDS

# The examples are built in a target directory of their own: the packer builds the library alone
# (without the examples' dev-dependencies), and the two builds would otherwise overwrite each
# other's cdylib and rebuild it every time.
EXAMPLES_TARGET=target/report-build
step "build: the tvms and report_facts examples ($EXAMPLES_TARGET)"
CARGO_TARGET_DIR=$EXAMPLES_TARGET cargo build --release --quiet --example tvms --example report_facts \
    || fail "cargo build --example tvms --example report_facts"

# The report's own FMUs (this machine's binary only), packed in a target directory of its own:
# target/fmu/ holds the all-platform archives of the test command, which a linux64-only repack
# must not replace. fmu-build packs the FMI 2.0 and the FMI 3.0 archive together; the report
# runs the FMI 3.0 one (a block of samples per doStep, the same samples as the FMI 2.0 one bit
# for bit). fmu-build rebuilds the libraries whenever it runs, so it runs only when the FMU is
# missing or older than one of the files it is built from (make-style; `touch` a file to force it).
FMU_TARGET=target/report-fmu
FMU=$FMU_TARGET/fmu/PittedGearPair-fmi3.fmu
inputs=(Cargo.toml Cargo.lock src gear-pair fmi-glue fmi3 modelDescription fmu-build)
if [[ ! -f $FMU ]] || [[ -n "$(find "${inputs[@]}" -type f -newer "$FMU" -print -quit)" ]]; then
    step "build: FMU for this machine (CARGO_TARGET_DIR=$FMU_TARGET cargo run --release -p fmu-build)"
    CARGO_TARGET_DIR=$FMU_TARGET cargo run --release --quiet -p fmu-build || fail "fmu-build (packing $FMU)"
else
    step "build: $FMU is newer than its sources, reused"
fi

step "python environment (scripts/venv.sh)"
PYTHON="$(bash scripts/venv.sh)" || fail "python environment (scripts/venv.sh)"

step "report generator (tools/report/report.py)"
"$PYTHON" tools/report/report.py --out out/report --fmu "$FMU" \
    --tvms-example "$EXAMPLES_TARGET/release/examples/tvms" \
    --facts-example "$EXAMPLES_TARGET/release/examples/report_facts" "$@" || fail "report generator"
printf 'report.sh: OK in %d s: open out/report/report.html\n' $((SECONDS - start))
