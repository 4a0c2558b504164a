#!/usr/bin/env bash
# Coverage-guided fuzzing of the FMU's parsers and C API (the targets in fuzz/fuzz_targets/).
#
#   bash scripts/fuzz.sh TARGET SECONDS     one target for SECONDS of fuzzing
#   bash scripts/fuzz.sh all SECONDS        every target in turn, SECONDS each, from the committed
#                                           seeds only
#   bash scripts/fuzz.sh check              every target in turn for a fixed number of inputs
#                                           (CHECK_RUNS below) from the committed seeds with a
#                                           fixed seed: the same inputs in the same order on
#                                           every machine, so the result does not depend on the
#                                           machine's speed (what the test command runs)
#   bash scripts/fuzz.sh list               the target names
#
# Installs the pinned cargo-fuzz if it is missing, builds the targets with the strongest
# sanitizer the toolchain's runtimes allow (AddressSanitizer with LeakSanitizer where
# librustc-*_rt.asan.a is present; otherwise coverage only, and it says so), seeds each run with
# the committed corpus fuzz/corpus/TARGET (read only; new inputs go to target/fuzz/corpus/TARGET)
# and fails on a crash, a leak report or an input that takes over 1 s. A failing input is
# saved under target/fuzz/artifacts/TARGET/; commit it to tests/fixtures/fuzz-regressions/TARGET/
# (tests/fuzz_regressions.rs replays those) once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."

CARGO_FUZZ_VERSION=0.13.2
TARGETS=(snapshot_capi snapshot_decode pitting_custom model_description call_sequence fmi3_call_sequence)
# Inputs per target in `check`, about 20-30 s each on a 2-core machine.
declare -A CHECK_RUNS=(
    [snapshot_capi]=15000 [snapshot_decode]=60000 [pitting_custom]=300000
    [model_description]=60000 [call_sequence]=15000 [fmi3_call_sequence]=15000
)
OUT=target/fuzz

die() { printf 'fuzz.sh: %s\n' "$*" >&2; exit 1; }
usage() { die "usage: scripts/fuzz.sh TARGET|all SECONDS   (targets: ${TARGETS[*]})"; }

[[ ${1:-} == list ]] && { printf '%s\n' "${TARGETS[@]}"; exit 0; }
if [[ ${1:-} == check && $# -eq 1 ]]; then
    TARGET=check SECONDS_EACH=0
else
    [[ $# -eq 2 ]] || usage
    TARGET=$1 SECONDS_EACH=$2
    [[ $SECONDS_EACH =~ ^[1-9][0-9]*$ ]] || usage
fi
if [[ $TARGET == all || $TARGET == check ]]; then
    RUN=("${TARGETS[@]}")
else
    [[ " ${TARGETS[*]} " == *" $TARGET "* ]] || usage
    RUN=("$TARGET")
fi

if ! cargo fuzz --version 2>/dev/null | grep -qF "$CARGO_FUZZ_VERSION"; then
    printf 'fuzz.sh: installing cargo-fuzz %s\n' "$CARGO_FUZZ_VERSION"
    cargo install --locked cargo-fuzz --version "$CARGO_FUZZ_VERSION" || die "cargo install cargo-fuzz"
fi

# cargo-fuzz passes -Z flags (sanitizer, coverage instrumentation); a stable toolchain accepts
# them with RUSTC_BOOTSTRAP. The sanitizer runtimes ship with the toolchain's std or not at all.
export RUSTC_BOOTSTRAP=1
HOST=$(rustc -vV | sed -n 's/^host: //p')
RTDIR="$(rustc --print sysroot)/lib/rustlib/$HOST/lib"
if compgen -G "$RTDIR/librustc-*_rt.asan.a" >/dev/null; then
    SANITIZER=address
    SAN_NOTE="AddressSanitizer + LeakSanitizer ($(basename "$(compgen -G "$RTDIR/librustc-*_rt.asan.a" | head -n1)"))"
else
    SANITIZER=none
    SAN_NOTE="none: no librustc-*_rt.asan.a in $RTDIR, coverage guidance only"
fi
printf 'fuzz.sh: sanitizer: %s\n' "$SAN_NOTE"

FUZZ_FLAGS=(--fuzz-dir fuzz --target-dir "$OUT/build" --sanitizer "$SANITIZER" --release --debug-assertions)
started=$SECONDS
cargo fuzz build "${FUZZ_FLAGS[@]}" || die "cargo fuzz build"
printf 'fuzz.sh: build took %d s\n' $((SECONDS - started))

# `check` runs without address randomization where the kernel allows it (setarch -R).
RUNNER=()
NO_ASLR=
if [[ $TARGET == check ]]; then
    if setarch "$(uname -m)" -R true 2>/dev/null; then
        RUNNER=(setarch "$(uname -m)" -R)
        NO_ASLR=1
    else
        printf 'fuzz.sh: setarch -R is refused here: addresses are randomized, so the run may differ from the last\n'
    fi
fi

SUMMARY=()
for t in "${RUN[@]}"; do
    corpus="$OUT/corpus/$t"
    if [[ $TARGET == all || $TARGET == check ]]; then
        # Earlier long runs' corpora hold slow inputs (see the timeout below); these modes
        # start from the committed seeds every time.
        corpus="$OUT/fresh/$t"
        rm -rf "$corpus"
    fi
    # The test command fuzzes a fixed number of inputs with a fixed seed: every run tries the
    # same inputs in the same order whatever the machine's speed, so a finding reproduces and
    # a clean run is not luck of the draw. Timed runs draw a fresh seed each time.
    budget=(-max_total_time="$SECONDS_EACH")
    what="$SECONDS_EACH s"
    seeds=("fuzz/corpus/$t")
    mkdir -p "$corpus" "$OUT/artifacts/$t" "$OUT/logs"
    if [[ $TARGET == check ]]; then
        # libFuzzer reads a corpus folder in the file system's directory order, which differs
        # between file systems, and shuffles from there: the same seed on another machine
        # would try other inputs. Named files are read in the order given.
        list="$OUT/logs/$t.seeds"
        (cd "fuzz/corpus/$t" && LC_ALL=C ls) | sed "s|^|fuzz/corpus/$t/|" | paste -sd, | tr -d "\n" >"$list"
        # Two more things make a run differ from the last with the same seed: libFuzzer rereads
        # its output folder every second (-reload), and it takes the operands of comparisons as
        # mutation hints, addresses among them, which ASLR moves.
        budget=(-runs="${CHECK_RUNS[$t]}" -seed=1 -seed_inputs=@"$list" -reload=0)
        seeds=()
        what="${CHECK_RUNS[$t]} inputs, seed 1${NO_ASLR:+, no ASLR}"
    fi
    log="$OUT/logs/$t.log"
    printf '\nfuzz.sh: %s for %s (sanitizer %s), log %s\n' "$t" "$what" "$SANITIZER" "$log"
    # The workspace's own model descriptions are tens of kB; libFuzzer's default cap is 4 kB.
    max_len=()
    [[ $t == model_description ]] && max_len=(-max_len=65536)
    # An input over 1 s is a finding. A forged runaway state is refused within the dynamics'
    # work budget for one step (scaled to the step's internal grid steps): 0.1-0.3 s in this
    # instrumented build for the slowest inputs found (tests/fixtures/fuzz-regressions/).
    timeout=1
    rc=0
    t0=$SECONDS
    # LeakSanitizer reports (and fails on) leaks at the end of each input; the committed seeds
    # are read, never written.
    "${RUNNER[@]}" cargo fuzz run "${FUZZ_FLAGS[@]}" "$t" "$corpus" "${seeds[@]}" -- \
        "${budget[@]}" -timeout="$timeout" -rss_limit_mb=2048 -print_final_stats=1 \
        "${max_len[@]}" -artifact_prefix="$OUT/artifacts/$t/" >"$log" 2>&1 || rc=$?
    done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n1 || true)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n1)
    rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n1)
    cov=$(grep -oE 'cov: [0-9]+' <<<"$done_line" | tail -n1 || true)
    line="$t: ${execs:-?} executions, ${rate:-?} exec/s, ${cov:-cov: ?} edges, $((SECONDS - t0)) s, exit $rc"
    SUMMARY+=("$line")
    printf 'fuzz.sh: %s\n' "$line"
    if [[ $rc -ne 0 ]]; then
        grep -E 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|panicked at|SUMMARY:|Test unit written' "$log" | head -n 20 >&2 || true
        tail -n 40 "$log" >&2
        die "$t failed (exit $rc): crash, leak or timeout; the input is in $OUT/artifacts/$t/"
    fi
done
printf '\nfuzz.sh: sanitizer %s, %d s in all (build included)\n' "$SANITIZER" $((SECONDS - started))
printf 'fuzz.sh: %s\n' "${SUMMARY[@]}"
