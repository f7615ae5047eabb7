#!/usr/bin/env bash
# Monte Carlo of seed A's identification study (DIGEST A.13, SamSat-QB50): N noise seeds of
# scenarios/passive-aero-3u-stabiliser.toml, each identified from its MCAP with the magnetometer alone
# and with the angular-rate sensor alone. Writes docs/seed_a_identification_mc.csv (one row per run and
# sensor) and prints the per-group summary that docs/seed-a-identification.md quotes.
#
#   scripts/seed_a_identification.sh [N]        (default N = 10)
#
# With --loop instead: the loop closed (tests/tests/seed_a_identification_loop.rs, release): the seed A
# 3U of scenarios/reorientation-3u-fourier.toml with a wrong on-board model, identified from a passive
# phase, re-planned and flown again; prints both flights (wrong and identified model) and writes the
# output to docs/seed_a_identification_loop.txt.
#
#   scripts/seed_a_identification.sh --loop
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--loop" ]; then
    export CARGO_PROFILE_DEV_DEBUG=line-tables-only
    cargo test --release -q -p adcs-validation --test validation seed_a_identification_loop -- \
        --ignored --nocapture --test-threads 1 2>&1 | grep -v '^$' | tee docs/seed_a_identification_loop.txt
    exit "${PIPESTATUS[0]}"
fi
n="${1:-10}"
out=docs/seed_a_identification_mc.csv
cargo run --release -q -p adcs-validation --example seed_a_identification_mc -- \
    scenarios/passive-aero-3u-stabiliser.toml "$n" "$out"
python3 - "$out" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for obs in ("mag", "gyro"):
    r = [x for x in rows if x["observables"] == obs]
    if not r:
        continue
    def stat(k):
        v = [float(x[k]) for x in r]
        return 100 * statistics.median(v), 100 * max(v)
    print(f"{obs} ({len(r)} runs): median / max relative error, %")
    for k, name in (("err_w", "W"), ("err_u", "U"), ("err_p", "P"), ("err_k", "K"),
                    ("static_margin_err", "l_stab"), ("static_margin_rel_sigma", "l_stab 1-sigma (covariance)")):
        med, mx = stat(k)
        print(f"  {name:30s} {med:10.4g} {mx:10.4g}")
    bad = [x["seed"] for x in r if float(x["rms_weighted_residual"]) > 1.1]
    print(f"  fits in a wrong basin (weighted residual RMS > 1.1): {len(bad)} of {len(r)} (seeds {bad})")
PY
