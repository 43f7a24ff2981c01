#!/usr/bin/env bash
# How a sweep's cost grows: wall time and max RSS of `busdyn sweep` (release CLI) against the
# run duration (10 ... 1000 s), the grid size (25 ... ~10^5 cases) and the thread count (1, 2),
# measured with /usr/bin/time -v. Prints a Markdown table for benches/README.md.
#
# Usage: bash benches/sweep_growth.sh [path/to/busdyn]   (default target/release/busdyn)
set -euo pipefail
cd "$(dirname "$0")/.."
exe="${1:-target/release/busdyn}"
[ -x "$exe" ] || { echo "build it first: cargo build --release -p busdyn-cli" >&2; exit 1; }

measure() { # label threads args...
    local label="$1" threads="$2"
    shift 2
    local log
    log="$(mktemp)"
    /usr/bin/time -v "$exe" sweep --threads "$threads" "$@" >/dev/null 2>"$log"
    local wall rss cases
    wall="$(grep 'Elapsed (wall clock)' "$log" | awk '{print $NF}')"
    rss="$(grep 'Maximum resident' "$log" | awk '{print $NF}')"
    rm -f "$log"
    # m:ss.xx to seconds
    local secs
    secs="$(echo "$wall" | awk -F: '{ if (NF == 3) print $1*3600 + $2*60 + $3; else print $1*60 + $2 }')"
    echo "| $label | $threads | $secs | $(awk -v k="$rss" 'BEGIN { printf "%.1f", k / 1024 }') |"
}

echo "| study | threads | wall s | max RSS MB |"
echo "|---|---|---|---|"
for threads in 1 2; do
    for steps in 5 10 32 100 317; do
        measure "grid ${steps}x${steps} = $((steps * steps)) cases, 7 s runs" "$threads" --steps "$steps"
    done
done
# The largest grid again with every row streamed into a CSV file (chunks of 4096 cases).
out_dir="$(mktemp -d)"
for threads in 1 2; do
    measure "grid 317x317 = 100489 cases, 7 s runs, --out CSV" "$threads" --steps 317 --out "$out_dir/rows.csv"
done
rm -rf "$out_dir"
# Duration: a class-A road long enough for 1000 s at 80 km/h (22.2 km), 5 x 5 grid.
for threads in 1 2; do
    for dur in 10 100 1000; do
        measure "5x5 grid, ${dur} s runs (class A, 23 km road)" "$threads" \
            --steps 5 --duration "$dur" --class A --length 23000
    done
done
