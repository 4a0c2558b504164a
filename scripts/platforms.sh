#!/usr/bin/env bash
# Every platform of the three FMUs (PittedGearPair, DcMotor, Load): installs the cross tools
# from the registries, cross-builds linux64 (glibc 2.17), win64 and aarch64-linux, packs the
# FMUs with all three binaries (fmu-build checks each binary and refuses to pack a bad one),
# then runs the plain-C hosts of tests/c-host on each binary (fmu_host.c for the FMI 2.0
# archives, fmu_host3.c for PittedGearPair-fmi3.fmu): natively, under wine and under
# qemu-user, comparing every output with the x86_64 Linux run.
#
#   bash scripts/platforms.sh            # tools + build + pack + host (what scripts/test.sh runs)
#   bash scripts/platforms.sh tools      # only install the tools and record their versions
#   bash scripts/platforms.sh build      # tools, then the cross builds into target/platforms/
#
# Tools (versions written to target/platforms/versions.txt):
#   apt:   rustc-web, cargo-web, rust-web-src (Debian's current Rust, whose std sources let
#          cargo -Zbuild-std build std for win64 and aarch64: rustup cannot download targets
#          here), gcc-mingw-w64-x86-64, gcc-aarch64-linux-gnu, libc6-dev-arm64-cross,
#          qemu-user, wine64, wine
#   cargo: cargo-zigbuild (cargo install --locked, pinned below)
#   pip:   ziglang (pinned in scripts/platforms-requirements.txt, venv target/zig-venv): zig is
#          the linker that targets glibc 2.17 for both Linux binaries
# Outputs: target/platforms/<folder>/<lib file> (+ .facts, build-seconds), the hosts in
# target/platforms/host/, host outputs and table.md in target/platforms/runs/.
set -euo pipefail
cd "$(dirname "$0")/.."

CARGO_ZIGBUILD_VERSION=0.25.0
# The Debian toolchain this was tested with; it follows Debian's security updates, so another
# version only gets a warning (the binary checks and the host comparison still decide).
DEBIAN_RUST_TESTED=1.96.0
APT_PACKAGES=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 gcc-aarch64-linux-gnu
    libc6-dev-arm64-cross qemu-user wine64 wine)
PACKAGES=(pitted-gear-pair dc-motor-fmu load-fmu)
OUT=target/platforms
ZIG_VENV=target/zig-venv
DEBIAN_CARGO=/usr/bin/cargo
DEBIAN_RUSTC=/usr/bin/rustc

say() { printf 'platforms.sh: %s\n' "$*" >&2; }
die() { printf 'platforms.sh: FAILED: %s\n' "$*" >&2; exit 1; }

tools() {
    local missing=()
    for p in "${APT_PACKAGES[@]}"; do
        dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
    done
    if [[ ${#missing[@]} -gt 0 ]]; then
        local apt=()
        if [[ $(id -u) == 0 ]]; then apt=(apt-get); elif sudo -n true 2>/dev/null; then apt=(sudo -n apt-get); fi
        [[ ${#apt[@]} -gt 0 ]] || die "missing Debian packages ${missing[*]}; install them as root: apt-get install ${missing[*]}"
        say "installing ${missing[*]} with apt-get"
        # Lists first: stale ones install an older rustc-web (1.85 was seen) that cannot build
        # this code, and the install itself succeeds, so a retry after a failure would not help.
        "${apt[@]}" -o DPkg::Lock::Timeout=600 update -qq >/dev/null || die "apt-get update"
        "${apt[@]}" -o DPkg::Lock::Timeout=600 install -y -qq --no-install-recommends "${missing[@]}" >/dev/null \
            || die "apt-get install ${missing[*]}"
    fi
    if [[ "$(cargo-zigbuild --version 2>/dev/null)" != "cargo-zigbuild $CARGO_ZIGBUILD_VERSION" ]]; then
        say "installing cargo-zigbuild $CARGO_ZIGBUILD_VERSION (cargo install --locked)"
        cargo install --locked --quiet cargo-zigbuild --version "$CARGO_ZIGBUILD_VERSION" || die "cargo install cargo-zigbuild"
    fi
    local stamp
    stamp="$( { sha256sum scripts/platforms-requirements.txt; python3 --version; } | sha256sum | cut -d' ' -f1)"
    if [[ ! -x $ZIG_VENV/bin/python || "$(cat "$ZIG_VENV/.requirements-stamp" 2>/dev/null)" != "$stamp" ]]; then
        say "creating $ZIG_VENV from scripts/platforms-requirements.txt"
        rm -rf "$ZIG_VENV"
        python3 -m venv "$ZIG_VENV" || die "python3 -m venv (on Debian: apt-get install python3-venv)"
        "$ZIG_VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r scripts/platforms-requirements.txt \
            || die "pip install -r scripts/platforms-requirements.txt"
        echo "$stamp" > "$ZIG_VENV/.requirements-stamp"
    fi
    local debian_rust
    debian_rust="$("$DEBIAN_RUSTC" --version | cut -d' ' -f2)"
    [[ $debian_rust == "$DEBIAN_RUST_TESTED" ]] \
        || say "warning: Debian's rustc-web is $debian_rust; this script was tested with $DEBIAN_RUST_TESTED"
    mkdir -p "$OUT"
    {
        echo "# Tools used by scripts/platforms.sh ($(date -u +%Y-%m-%dT%H:%MZ))"
        echo "rustup toolchain (linux64): $(rustc --version)"
        echo "Debian toolchain (win64, aarch64-linux): $("$DEBIAN_RUSTC" --version); $("$DEBIAN_CARGO" --version)"
        cargo-zigbuild --version
        echo "zig (PyPI ziglang): $("$ZIG_VENV/bin/python" -m ziglang version)"
        dpkg-query -W -f='${Package} ${Version}\n' "${APT_PACKAGES[@]}"
    } > "$OUT/versions.txt"
    cat "$OUT/versions.txt" >&2
}

# Runs "$@" and writes its wall time, s, to $OUT/<folder>/build-seconds.
timed() {
    local folder=$1; shift
    local t0 t1
    t0=$(date +%s.%N)
    "$@"
    t1=$(date +%s.%N)
    mkdir -p "$OUT/$folder"
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.0f\n", b - a }' > "$OUT/$folder/build-seconds"
}

# Copies each package's cdylib from a cargo target directory into $OUT/<folder>/.
collect() {
    local folder=$1 dir=$2 ext=$3 prefix=$4
    for pkg in "${PACKAGES[@]}"; do
        local lib=${pkg//-/_}
        cp "$dir/$prefix$lib.$ext" "$OUT/$folder/" || die "$dir/$prefix$lib.$ext was not built"
    done
}

package_args() { for p in "${PACKAGES[@]}"; do printf -- '-p\n%s\n' "$p"; done; }

build() {
    local pkgs
    mapfile -t pkgs < <(package_args)
    # zig must be found as `python -m ziglang`; rustup's cargo stays ahead of Debian's.
    local zig_path="$PWD/$ZIG_VENV/bin:$PATH"

    say "linux64: cargo zigbuild (rustup toolchain) for x86_64-unknown-linux-gnu.2.17"
    timed linux64 env PATH="$zig_path" CARGO_TARGET_DIR=target/cross-linux64 \
        cargo zigbuild --release --lib "${pkgs[@]}" --target x86_64-unknown-linux-gnu.2.17 \
        || die "linux64 build"
    collect linux64 target/cross-linux64/x86_64-unknown-linux-gnu/release so lib

    # Debian's cargo and rustc (first on PATH only for these builds) build std from source.
    local shim="$PWD/target/debian-rust-bin"
    mkdir -p "$shim"
    ln -sf "$DEBIAN_CARGO" "$shim/cargo"
    ln -sf "$DEBIAN_RUSTC" "$shim/rustc"
    local zigbuild
    zigbuild="$(command -v cargo-zigbuild)"

    say "win64: Debian cargo -Zbuild-std for x86_64-pc-windows-gnu (linker x86_64-w64-mingw32-gcc)"
    timed win64 env PATH="$shim:$PATH" RUSTC="$DEBIAN_RUSTC" RUSTC_BOOTSTRAP=1 \
        CARGO_TARGET_DIR=target/cross \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        "$DEBIAN_CARGO" build --release --lib "${pkgs[@]}" --target x86_64-pc-windows-gnu \
        -Zbuild-std=std,panic_unwind || die "win64 build"
    collect win64 target/cross/x86_64-pc-windows-gnu/release dll ""

    say "aarch64-linux: cargo zigbuild with Debian cargo -Zbuild-std for aarch64-unknown-linux-gnu.2.17"
    timed aarch64-linux env PATH="$shim:$zig_path" RUSTC="$DEBIAN_RUSTC" RUSTC_BOOTSTRAP=1 \
        CARGO_TARGET_DIR=target/cross \
        "$zigbuild" zigbuild --release --lib "${pkgs[@]}" --target aarch64-unknown-linux-gnu.2.17 \
        -Zbuild-std=std,panic_unwind || die "aarch64-linux build"
    collect aarch64-linux target/cross/aarch64-unknown-linux-gnu/release so lib

    # ---- FMI 3.0 binary: begin -----------------------------------------------------------
    # Built on its own per platform, so cargo compiles the gear crate without its fmi2*
    # exports (built together with the FMI 2.0 packages, feature unification would add them);
    # fmu-build checks each for exactly the 75 fmi3* exports.
    local fmi3=(-p pitted-gear-pair-fmi3)
    say "FMI 3.0 binary: linux64, win64, aarch64-linux"
    env PATH="$zig_path" CARGO_TARGET_DIR=target/cross-linux64 \
        cargo zigbuild --release --lib "${fmi3[@]}" --target x86_64-unknown-linux-gnu.2.17 \
        || die "linux64 FMI 3.0 build"
    cp target/cross-linux64/x86_64-unknown-linux-gnu/release/libpitted_gear_pair_fmi3.so "$OUT/linux64/" \
        || die "linux64 FMI 3.0 binary missing"
    env PATH="$shim:$PATH" RUSTC="$DEBIAN_RUSTC" RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=target/cross \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        "$DEBIAN_CARGO" build --release --lib "${fmi3[@]}" --target x86_64-pc-windows-gnu \
        -Zbuild-std=std,panic_unwind || die "win64 FMI 3.0 build"
    cp target/cross/x86_64-pc-windows-gnu/release/pitted_gear_pair_fmi3.dll "$OUT/win64/" \
        || die "win64 FMI 3.0 binary missing"
    env PATH="$shim:$zig_path" RUSTC="$DEBIAN_RUSTC" RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR=target/cross \
        "$zigbuild" zigbuild --release --lib "${fmi3[@]}" --target aarch64-unknown-linux-gnu.2.17 \
        -Zbuild-std=std,panic_unwind || die "aarch64-linux FMI 3.0 build"
    cp target/cross/aarch64-unknown-linux-gnu/release/libpitted_gear_pair_fmi3.so "$OUT/aarch64-linux/" \
        || die "aarch64-linux FMI 3.0 binary missing"
    # ---- FMI 3.0 binary: end -------------------------------------------------------------
}

pack() {
    # The packers, and this machine's own cargo build of the three cdylibs in the same
    # resolution (the C host compares it with the shipped linux64 binary; bench_fmu times both).
    local pkgs
    mapfile -t pkgs < <(package_args)
    cargo build --release -q -p fmu-build -p drivetrain-ssp "${pkgs[@]}" || die "cargo build --release (packers, cdylibs)"
    say "packing every FMU with all platforms (fmu-build checks each binary)"
    target/release/fmu-build --all-platforms || die "fmu-build --all-platforms (FMI 2.0 and FMI 3.0 archives)"
    target/release/drivetrain-ssp --all-platforms || die "drivetrain-ssp --all-platforms"
}

host() {
    local h=$OUT/host
    mkdir -p "$h"
    local cflags=(-std=c99 -O2 -Wall -Wextra -Werror)
    cc "${cflags[@]}" -o "$h/fmu_host-linux64" tests/c-host/fmu_host.c -ldl || die "native C host"
    aarch64-linux-gnu-gcc "${cflags[@]}" -o "$h/fmu_host-aarch64-linux" tests/c-host/fmu_host.c -ldl \
        || die "aarch64 C host"
    x86_64-w64-mingw32-gcc "${cflags[@]}" -o "$h/fmu_host-win64.exe" tests/c-host/fmu_host.c || die "win64 C host"
    # ---- FMI 3.0 C host: begin ----------------------------------------------------------
    cc "${cflags[@]}" -o "$h/fmu_host3-linux64" tests/c-host/fmu_host3.c -ldl || die "native FMI 3.0 C host"
    aarch64-linux-gnu-gcc "${cflags[@]}" -o "$h/fmu_host3-aarch64-linux" tests/c-host/fmu_host3.c -ldl \
        || die "aarch64 FMI 3.0 C host"
    x86_64-w64-mingw32-gcc "${cflags[@]}" -o "$h/fmu_host3-win64.exe" tests/c-host/fmu_host3.c \
        || die "win64 FMI 3.0 C host"
    # ---- FMI 3.0 C host: end ------------------------------------------------------------
    # Test-only: wine 8 lacks bcryptprimitives.dll (see the stub's header); beside the host exe,
    # where the Windows loader looks first.
    x86_64-w64-mingw32-gcc -std=c99 -O2 -Wall -Wextra -Werror -shared -o "$h/bcryptprimitives.dll" \
        tests/c-host/bcryptprimitives_stub.c -ladvapi32 || die "bcryptprimitives stub"
    mkdir -p "$OUT/runs"
    python3 tests/c-host/run_hosts.py --hosts "$h" --work "$OUT/runs" --cargo-build-dir target/release \
        --facts "$OUT" --build-seconds "$OUT" \
        --fmu target/fmu/PittedGearPair.fmu --fmu target/fmu/DcMotor.fmu --fmu target/fmu/Load.fmu \
        --fmu target/fmu/PittedGearPair-fmi3.fmu \
        || die "C host on every platform (tests/c-host/run_hosts.py)"
}

case ${1:-all} in
    tools) tools ;;
    build) tools; build ;;
    all) tools; build; pack; host ;;
    *) die "unknown command $1; use tools, build or all" ;;
esac
