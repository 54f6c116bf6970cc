#!/usr/bin/env bash
# Records the behaviour goldens that crates/cli/tests/golden.rs compares against: every output of
# `cuff run` on the three shipped shank scenes (PNG pictures and limb_pressure.vtp aside), a
# 48-design sweep of the shipped space, `cuff validate --json`, both shipped indentation cases and
# the metrics of the shipped Tekscan sample. Recorded before the workspace redesign (issue 11);
# re-record only when a change is meant to change results, and say so in the commit.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -p cuff-cli
bin="${CARGO_TARGET_DIR:-target}/release/cuff"
out=tests/golden
for s in h3-shank custom-shank custom-clamp-shank; do
    rm -rf "$out/$s"
    "$bin" run "designs/$s.ron" --out "$out/$s" > /dev/null
    # pictures, the painted limb (limb_pressure.vtp) and a gait sequence's step-by-step files
    # (gait.csv, gait_sensor_*.asf) and report.html are not compared (golden.rs: UNRECORDED,
    # UNRECORDED_PREFIXES)
    rm -f "$out/$s"/*.png "$out/$s"/limb_pressure.vtp "$out/$s"/report.html "$out/$s"/gait.csv "$out/$s"/gait_sensor_*.asf
done
"$bin" sweep designs/h3-shank-space.ron --lhs 48 --seed 7 --threads 2 --out "$out/sweep.csv" 2> /dev/null
"$bin" validate --json > "$out/validate.json"
for c in indent-cylinder-layer indent-thesis-sphere; do
    "$bin" indent "designs/$c.ron" --json > "$out/$c.json"
done
"$bin" metrics designs/sample-9811e.asf --json > "$out/metrics.json"
