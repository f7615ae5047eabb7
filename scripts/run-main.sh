#!/usr/bin/env bash
# The main job: simulate the shipped detumble-3u scenario end to end (flight code in f32 at 10 Hz in the
# loop), print its summary and write its MCAP log to out/detumble-3u.mcap. Extra arguments go to
# `adcs-sim run` (e.g. --duration 3600, --seed 2).
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v cargo >/dev/null; then
  echo "Rust is required: install it with rustup (https://rustup.rs), then rerun." >&2
  exit 1
fi
cargo build --release -q -p adcs-sim --bin adcs-sim
exec ./target/release/adcs-sim run scenarios/detumble-3u.toml --out out/detumble-3u.mcap "$@"
