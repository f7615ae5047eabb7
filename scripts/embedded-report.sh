#!/usr/bin/env bash
# Embedded report: proves adcs-core fits the Cortex-M4F on-board computer and writes docs/embedded-budget.md.
#
#   1. builds adcs-core alone for thumbv7em-none-eabihf with no default features (a workspace build could
#      hide a std dependency through feature unification);
#   2. links the firmware probe (crates/adcs-fw-probe) with `panic-never` (must succeed) and with
#      `panic-never,deliberate-panic` (must fail on the undefined panic symbol: the self-test), then the
#      panic-never flight image once per supported build profile (opt-level s/z/2/3, LTO or not,
#      overflow checks or not);
#   3. reports flash, static RAM and the largest functions (arm-none-eabi-size / nm);
#   4. runs the probe under QEMU (mps2-an386, -icount shift=0) and reads instructions per call;
#   5. computes the static worst-case stack of the flight image (the f32 flight application alone,
#      `--features flight-image`, which the memory budgets bound) with nightly and rust-src;
#   6. writes docs/embedded-budget.md and exits non-zero if any budget in
#      crates/adcs-fw-probe/budgets.toml is exceeded or a measured step has no budget.
#
# Usage: scripts/embedded-report.sh            (from any directory; needs no terminal)
# Environment: QEMU_TIMEOUT (seconds, default 300);
#   ADCS_BUDGET_ADVISORY=1 reports exceeded per-step/memory budgets without failing (link checks still fail).
# Installs what is missing, idempotently: the rustup target, the nightly toolchain with rust-src (step 5),
# and (apt, as root or via sudo) qemu-system-arm, binutils-arm-none-eabi and python3.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
PROBE="$ROOT/crates/adcs-fw-probe"
TARGET=thumbv7em-none-eabihf
WORK="$PROBE/target/embedded-report"
DOC="$ROOT/docs/embedded-budget.md"
QEMU_TIMEOUT="${QEMU_TIMEOUT:-300}"
export CARGO_TERM_COLOR=never

say() { printf '==> %s\n' "$*"; }
die() { printf 'embedded-report: %s\n' "$*" >&2; exit 1; }

# ---- tools -------------------------------------------------------------------------------------------
command -v cargo >/dev/null || die "cargo not found (install Rust with rustup)"
if ! rustup target list --installed | grep -qx "$TARGET"; then
    say "rustup target add $TARGET"
    rustup target add "$TARGET"
fi
apt_needed=()
command -v qemu-system-arm >/dev/null || apt_needed+=(qemu-system-arm)
{ command -v arm-none-eabi-size && command -v arm-none-eabi-nm && command -v arm-none-eabi-objdump; } \
    >/dev/null || apt_needed+=(binutils-arm-none-eabi)
command -v python3 >/dev/null || apt_needed+=(python3)
if ((${#apt_needed[@]})); then
    sudo_cmd=()
    [[ "$(id -u)" -eq 0 ]] || sudo_cmd=(sudo)
    say "apt-get install ${apt_needed[*]}"
    "${sudo_cmd[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq "${apt_needed[@]}" >/dev/null
fi

rm -rf "$WORK"
mkdir -p "$WORK" "$(dirname "$DOC")"
CHECKS="$WORK/checks.txt"
: >"$CHECKS"

# ---- 1. adcs-core alone, no_std ----------------------------------------------------------------------
say "adcs-core for $TARGET, no default features"
(cd "$ROOT" && cargo build -q -p adcs-core --target "$TARGET" --no-default-features) \
    || die "adcs-core does not build for $TARGET without default features"
echo "\`cargo build -p adcs-core --target $TARGET --no-default-features\`: builds." >>"$CHECKS"
say "adcs-core for $TARGET with the defmt feature"
(cd "$ROOT" && cargo build -q -p adcs-core --target "$TARGET" --no-default-features --features defmt) \
    || die "adcs-core does not build for $TARGET with the defmt feature"
echo "\`cargo build -p adcs-core --target $TARGET --no-default-features --features defmt\`: builds (defmt::Format on the status and telemetry types)." >>"$CHECKS"

# ---- 2. panic-never link and its self-test -----------------------------------------------------------
# The deliberate-panic build goes first: both builds share one target directory and the same ELF path.
say "self-test: probe with a deliberate panic must fail to link"
if (cd "$PROBE" && cargo build --release --features panic-never,deliberate-panic) \
    >"$WORK/deliberate-panic.log" 2>&1; then
    die "the deliberate-panic build LINKED: panic-never does not detect panics"
fi
grep -q "__adcs_panic_path_linked" "$WORK/deliberate-panic.log" \
    || die "the deliberate-panic build failed for another reason (see $WORK/deliberate-panic.log)"
echo "\`--features panic-never,deliberate-panic\` (an out-of-bounds index): link fails on the undefined \`__adcs_panic_path_linked\`, as it must." >>"$CHECKS"

say "probe with panic-never must link"
(cd "$PROBE" && cargo build -q --release --features panic-never) \
    || die "panic-never link failed: a panic path survives in adcs-core or the probe (see the undefined symbol above)"
ELF="$WORK/adcs-fw-probe.elf"
cp "$PROBE/target/$TARGET/release/adcs-fw-probe" "$ELF"
echo "\`cargo build --release --features panic-never\` (in crates/adcs-fw-probe): links, so no panic path survives optimisation." >>"$CHECKS"

# ---- 2b. supported build profiles: one panic-never flight image per profile ------------------------
# The flight image with the operations interfaces (`--features ops`: `app::step::<f32>` with every law it
# dispatches, the TLE parse, SGP4, the parameter table validated at boot, a telecommand frame decoded,
# the telemetry record encoded, a checkpoint saved and restored): what a team's f32 application links.
# Every supported profile is gated on every run: opt-level s, z, 2 and 3, each with fat LTO or none,
# with and without overflow checks (labels pn-<opt>[-nolto][-oc]). One cargo profile, `pn` in
# crates/adcs-fw-probe/Cargo.toml, takes each combination from CARGO_PROFILE_PN_* in one target
# directory: the build scripts and proc macros are built once, each combination's artifacts are kept
# side by side (cargo hashes the settings into their names), so a later run rebuilds only what changed.
# Each must link against the undefined panic symbol; the table (with flash) goes into the report.
PROFILES_MD="$WORK/profiles.md"
{
    echo "| profile | opt-level | LTO | overflow checks | panic-never link | flash B | build s |"
    echo "|---|---|---|---|---|--:|--:|"
} >"$PROFILES_MD"
profiles_t0=$(date +%s)
n_profiles=0
for opt in s z 2 3; do
    for lto in fat off; do
        for oc in off on; do
            prof="pn-$opt"
            [[ "$lto" == off ]] && prof+="-nolto"
            [[ "$oc" == on ]] && prof+="-oc"
            say "panic-never flight image, profile $prof"
            t_start=$(date +%s)
            lto_value=fat
            [[ "$lto" == off ]] && lto_value=false
            oc_value=false
            [[ "$oc" == on ]] && oc_value=true
            if (cd "$PROBE" && CARGO_PROFILE_PN_OPT_LEVEL="$opt" CARGO_PROFILE_PN_LTO="$lto_value" \
                CARGO_PROFILE_PN_OVERFLOW_CHECKS="$oc_value" cargo build -q --profile pn \
                --features panic-never,ops --target-dir "$PROBE/target/profiles") \
                >"$WORK/profile-$prof.log" 2>&1; then
                result="links"
            else
                grep -q "__adcs_panic_path_linked" "$WORK/profile-$prof.log" \
                    && die "profile $prof: a panic path survives (see $WORK/profile-$prof.log)"
                die "profile $prof: the build failed for another reason (see $WORK/profile-$prof.log)"
            fi
            arm-none-eabi-size -A "$PROBE/target/profiles/$TARGET/pn/adcs-fw-probe" >"$WORK/size-$prof.txt"
            prof_flash=$(awk '$1==".vector_table"||$1==".text"||$1==".rodata"||$1==".data"{f+=$2} END{print f}' "$WORK/size-$prof.txt")
            echo "| \`$prof\` | $opt | $lto | $oc | $result | $prof_flash | $(( $(date +%s) - t_start )) |" >>"$PROFILES_MD"
            n_profiles=$((n_profiles + 1))
        done
    done
done
echo "Profile matrix: all $n_profiles supported profiles link the panic-never flight image with the operations interfaces, in $(( $(date +%s) - profiles_t0 )) s." >>"$CHECKS"

# ---- 3. sizes ----------------------------------------------------------------------------------------
arm-none-eabi-size -A "$ELF" >"$WORK/size.txt"
arm-none-eabi-nm -S --size-sort -C "$ELF" >"$WORK/nm.txt"
# The flight image (f32 flight application only) is what the memory budgets bound; it must link with
# panic-never too.
say "flight image (f32 application, panic-never) must link"
# Same target directory as the probe above (its ELF is already copied to $ELF): the dependencies are
# built once for both images.
(cd "$PROBE" && cargo build -q --release --features panic-never,flight-image) \
    || die "the flight image (--features panic-never,flight-image) failed to link"
arm-none-eabi-size -A "$PROBE/target/$TARGET/release/adcs-fw-probe" >"$WORK/size-flight.txt"
echo "\`cargo build --release --features panic-never,flight-image\`: the f32 flight image links with no panic path." >>"$CHECKS"

# The example firmware a team starts from (examples/flight_app.rs): parameters in flash, telemetry out,
# telecommands in, a checkpoint in .uninit RAM across a reset, overrun handling. It links with
# panic-never (sharing the probe's build of adcs-core), then runs under QEMU: boot, 30 cycles, reset,
# restore, 10 cycles; flight_app_check.py decodes its two telemetry records.
say "example firmware (examples/flight_app.rs, panic-never) must link and run"
(cd "$PROBE" && cargo build -q --release --example flight_app --features panic-never) \
    || die "the example firmware (--example flight_app --features panic-never) failed to link"
APP="$PROBE/target/$TARGET/release/examples/flight_app"
arm-none-eabi-size "$APP" | tee "$WORK/size-flight-app.txt"
if ! timeout "$QEMU_TIMEOUT" qemu-system-arm -machine mps2-an386 -cpu cortex-m4 \
    -semihosting-config enable=on,target=native -nographic -monitor none -serial none -kernel "$APP" \
    </dev/null >"$WORK/flight-app.log" 2>"$WORK/flight-app.err"; then
    cat "$WORK/flight-app.err" >&2
    die "the example firmware failed under QEMU (output in $WORK/flight-app.log)"
fi
python3 "$PROBE/flight_app_check.py" "$ROOT/crates/adcs-core/README.md" "$WORK/flight-app.log" \
    | tee "$WORK/flight-app-check.txt" || die "the example firmware's telemetry is not what it must be"
app_text=$(awk 'NR == 2 { print $1 }' "$WORK/size-flight-app.txt")
app_bss=$(awk 'NR == 2 { print $3 }' "$WORK/size-flight-app.txt")
echo "Example firmware (\`--example flight_app --features panic-never\`): links with no panic path, text $app_text B, bss $app_bss B; under QEMU: $(cat "$WORK/flight-app-check.txt")." >>"$CHECKS"

# ---- 4. QEMU run -------------------------------------------------------------------------------------
say "probe under QEMU (mps2-an386, -icount shift=0)"
qemu_cmd=(qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -icount shift=0
    -semihosting-config enable=on,target=native -nographic -monitor none -serial none -kernel "$ELF")
if ! timeout "$QEMU_TIMEOUT" "${qemu_cmd[@]}" </dev/null >"$WORK/qemu.log" 2>"$WORK/qemu.err"; then
    cat "$WORK/qemu.err" >&2
    die "QEMU run failed or timed out after ${QEMU_TIMEOUT}s (output in $WORK/qemu.log)"
fi
grep -q '^DONE' "$WORK/qemu.log" || die "probe output incomplete (see $WORK/qemu.log)"

# ---- 4b. the flight firmware (processor in the loop, crates/adcs-fw) ----------------------------------
# The image the simulator flies under QEMU (`adcs-sim run ... --fsw qemu`); built here (and by the PIL test
# when missing), its flash and static RAM gated against crates/adcs-fw/budgets.toml.
FW="$ROOT/crates/adcs-fw"
say "flight firmware (crates/adcs-fw) build and size"
fw_t0=$(date +%s)
# First with the panic-never handler (a call to a symbol that exists nowhere): the link fails if any
# panic path survives optimisation. Then the image the simulator flies, from the same sources.
(cd "$FW" && cargo build -q --release --features panic-never) \
    || die "the flight firmware (crates/adcs-fw) does not link with panic-never: a panic path survives (see the undefined __adcs_panic_path_linked above)"
echo "\`cargo build --release --features panic-never\` (in crates/adcs-fw): links, so no panic path survives optimisation." >>"$CHECKS"
(cd "$FW" && cargo build -q --release) || die "the flight firmware (crates/adcs-fw) failed to build"
FW_ELF="$FW/target/$TARGET/release/adcs-fw"
arm-none-eabi-size -A "$FW_ELF" >"$WORK/size-fw.txt"
read -r fw_flash fw_ram < <(awk '$1==".vector_table"||$1==".text"||$1==".rodata"{f+=$2} $1==".data"{f+=$2;r+=$2} $1==".bss"||$1==".uninit"{r+=$2} END{print f, r}' "$WORK/size-fw.txt")
read -r fw_flash_max fw_ram_max < <(python3 -c 'import sys,tomllib; m=tomllib.load(open(sys.argv[1],"rb"))["memory"]; print(m["flash_bytes"], m["static_ram_bytes"])' "$FW/budgets.toml")
echo "Flight firmware (\`crates/adcs-fw\`, release, built in $(( $(date +%s) - fw_t0 )) s): flash $fw_flash B (gate $fw_flash_max, DESIGN aim 65 536), static RAM $fw_ram B (gate $fw_ram_max); its loop's painted stack is reported per cycle in the PIL run (docs/pil-equivalence.md)." >>"$CHECKS"
(( fw_flash <= fw_flash_max )) || die "flight firmware flash $fw_flash B exceeds $fw_flash_max B (crates/adcs-fw/budgets.toml)"
(( fw_ram <= fw_ram_max )) || die "flight firmware static RAM $fw_ram B exceeds $fw_ram_max B (crates/adcs-fw/budgets.toml)"

# ---- 5. static worst-case stack ---------------------------------------------------------------------
# Frame sizes come from nightly's -Z emit-stack-sizes on a core rebuilt with -Z build-std=core, so the
# nightly toolchain and its rust-src are installed here when missing (idempotent; rustup's dist server).
# The stack budget is gated on every run: a missing toolchain or a failed build fails the report.
installed_nightly_components() { rustup component list --toolchain nightly --installed 2>/dev/null || true; }
if ! rustup run nightly rustc --version >/dev/null 2>&1; then
    say "rustup toolchain install nightly --profile minimal --component rust-src --no-self-update"
    rustup toolchain install nightly --profile minimal --component rust-src --no-self-update \
        || die "cannot install the nightly toolchain the stack analysis needs"
fi
if ! installed_nightly_components | grep -q '^rust-src'; then
    say "rustup component add rust-src --toolchain nightly"
    rustup component add rust-src --toolchain nightly \
        || die "cannot add rust-src to the nightly toolchain (needed by -Z build-std=core)"
fi
say "static stack (nightly, -Z emit-stack-sizes, -Z build-std=core)"
(cd "$PROBE" && RUSTFLAGS="-C link-arg=-Tlink.x -C symbol-mangling-version=v0 -Z emit-stack-sizes" \
    cargo +nightly build -q --release --features panic-never,flight-image -Z build-std=core \
    --target-dir "$PROBE/target/stack") >"$WORK/stack-build.log" 2>&1 \
    || { tail -n 30 "$WORK/stack-build.log" >&2; die "the stack-analysis build failed (see $WORK/stack-build.log)"; }
SELF="$PROBE/target/stack/$TARGET/release/adcs-fw-probe"
arm-none-eabi-objdump -d --no-show-raw-insn "$SELF" >"$WORK/stack-objdump.txt"
arm-none-eabi-nm -S -C "$SELF" >"$WORK/stack-nm.txt"
python3 "$PROBE/report.py" stack "$SELF" "$WORK/stack-objdump.txt" "$WORK/stack-nm.txt" "$WORK/stack.json" \
    || die "the static stack analysis failed"
[[ -s "$WORK/stack.json" ]] || die "the static stack analysis wrote no result"
stack_args=(--stack "$WORK/stack.json")

# ---- 6. report ---------------------------------------------------------------------------------------
say "writing ${DOC#"$ROOT"/}"
status=0
python3 "$PROBE/report.py" doc --log "$WORK/qemu.log" --size "$WORK/size.txt" --nm "$WORK/nm.txt" \
    --budgets "$PROBE/budgets.toml" --out "$DOC" --checks "$CHECKS" --root "$ROOT" --size-flight "$WORK/size-flight.txt" \
    --command "scripts/embedded-report.sh" --profiles "$PROFILES_MD" "${stack_args[@]}" || status=$?
if [[ "$status" -ne 0 && "${ADCS_BUDGET_ADVISORY:-0}" == 1 ]]; then
    # The link checks above (no_std build, panic-never link, deliberate-panic self-test) already passed:
    # only the per-step budgets are over, and ADCS_BUDGET_ADVISORY=1 asks to report them, not fail.
    say "budgets exceeded (advisory: ADCS_BUDGET_ADVISORY=1); see ${DOC#"$ROOT"/}"
    exit 0
fi
exit "$status"
