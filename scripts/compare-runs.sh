#!/usr/bin/env bash
# Bit-identity check for refactors: runs every shipped scenario (scenarios/*.toml) with the release
# binary and compares its summary (timing fields removed) and the payload fingerprint of its MCAP log
# (scripts/fingerprint_mcap.py: per topic, message count and SHA-256 over log time and data) with a
# baseline made the same way, e.g. from main before the change.
#
#   scripts/compare-runs.sh DIR --make-baseline   write DIR/NAME.json and DIR/NAME.fp
#   scripts/compare-runs.sh DIR                   compare with them; exit 0 when all are identical
#
# Needs python3 with the `mcap` package (pip install mcap).
set -euo pipefail
cd "$(dirname "$0")/.."
base="${1:?usage: compare-runs.sh BASELINE_DIR [--make-baseline]}"
mode="${2:-}"
mkdir -p "$base"
cargo build -q --release -p adcs-sim --bin adcs-sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
strip() { python3 -c '
import json, sys
timing = ("wall", "cpu", "speed", "per_s", "elapsed", "_us", "timing")
def clean(o):
    if isinstance(o, dict):
        return {k: clean(v) for k, v in o.items() if not any(s in k for s in timing)}
    if isinstance(o, list):
        return [clean(v) for v in o]
    return o
print(json.dumps(clean(json.load(open(sys.argv[1]))), indent=1, sort_keys=True))' "$1"; }
rc=0
for f in scenarios/*.toml; do
  n=$(basename "$f" .toml)
  if ! ./target/release/adcs-sim run "$f" --json --out "$tmp/$n.mcap" >"$tmp/$n.raw.json" 2>"$tmp/$n.err"; then
    echo "RUN FAILED $n"; cat "$tmp/$n.err"; rc=1; continue
  fi
  strip "$tmp/$n.raw.json" >"$tmp/$n.json"
  python3 scripts/fingerprint_mcap.py "$tmp/$n.mcap" >"$tmp/$n.fp"
  if [[ "$mode" == "--make-baseline" ]]; then
    cp "$tmp/$n.json" "$tmp/$n.fp" "$base/"
    echo "baseline $n"
  elif [[ ! -f "$base/$n.json" || ! -f "$base/$n.fp" ]]; then
    # A scenario added since the baseline has nothing to compare with: reported, not a failure.
    echo "NEW $n (no baseline)"
  elif diff -u "$base/$n.json" "$tmp/$n.json" >"$tmp/$n.jdiff" && diff -u "$base/$n.fp" "$tmp/$n.fp" >"$tmp/$n.fdiff"; then
    echo "IDENTICAL $n"
  else
    echo "DIFFERENT $n"; cat "$tmp/$n.jdiff" "$tmp/$n.fdiff" 2>/dev/null | head -60 || true; rc=1
  fi
done
exit $rc
