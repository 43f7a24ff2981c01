#!/usr/bin/env bash
# The wheel on its own: install WHEEL into a fresh virtual environment whose PATH has no cargo
# and no rustc, then check that it carries the command line and the module, and that
# `busdyn sweep` from the wheel gives the same CSV (byte for byte) and the same printed tables as
# the cargo-built binary CLI, and stops on Ctrl-C as the binary does.
#
# Usage: scripts/test_wheel.sh WHEEL CLI   (CLI: the cargo-built busdyn binary)
set -euo pipefail
wheel="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
cli="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"
python="${PYTHON:-python3}"
python="$(command -v "$python")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "== wheel test: $(basename "$wheel") ($(du -k "$wheel" | cut -f1) kB)"
"$python" -m venv "$work/venv"
# A PATH with the environment and the system's tools, and nothing that holds cargo or rustc.
clean_path="$work/venv/bin"
IFS=: read -r -a parts <<<"$PATH"
for d in "${parts[@]}"; do
    if [ -n "$d" ] && [ ! -x "$d/cargo" ] && [ ! -x "$d/rustc" ]; then
        clean_path="$clean_path:$d"
    fi
done
run() { env -i HOME="$HOME" PATH="$clean_path" LANG=C.UTF-8 "$@"; }
if run sh -c 'command -v cargo || command -v rustc' >/dev/null; then
    echo "test_wheel.sh: cargo or rustc is still on the cleaned PATH" >&2
    exit 1
fi
t0=$(date +%s.%N)
run "$work/venv/bin/python" -m pip install --quiet --disable-pip-version-check "$wheel"
t1=$(date +%s.%N)
echo "installed in $(awk "BEGIN { printf \"%.1f\", $t1 - $t0 }") s (numpy included)"

fail() { echo "test_wheel.sh: $*" >&2; exit 1; }
cd "$work"
version="$(run busdyn --version)"
[ "$version" = "$("$cli" --version)" ] || fail "busdyn --version: '$version'"
echo "busdyn --version: $version"
run busdyn sweep --threads 2 --out wheel.csv >wheel.txt
"$cli" sweep --threads 2 --out cargo.csv >cargo.txt
cmp wheel.csv cargo.csv || fail "the wheel's sweep CSV differs from the cargo binary's"
run "$work/venv/bin/python" -m busdyn sweep --threads 2 --out module.csv >module.txt
cmp module.csv cargo.csv || fail "python -m busdyn sweep CSV differs from the cargo binary's"
# The first line reports the elapsed time; everything after it must be identical.
for f in wheel.txt module.txt; do
    if ! diff <(tail -n +2 "$f" | grep -v '^wrote ') <(tail -n +2 cargo.txt | grep -v '^wrote '); then
        fail "$f differs from the cargo binary's output"
    fi
done
# Exit codes and the stdout/stderr split are the binary's.
set +e
run busdyn simulate --speed -5 >out.txt 2>err.txt
code=$?
set -e
[ "$code" -eq 2 ] || fail "busdyn simulate --speed -5 exited $code, not 2"
[ ! -s out.txt ] && grep -q "invalid speed" err.txt || fail "error not on stderr"
# Ctrl-C (SIGINT to the job's process group) stops a long sweep as it stops the binary
# (crates/busdyn-cli/tests/cli/hardening.rs, ctrl_c_stops_a_sweep_cleanly): exit code 130, "busdyn: interrupted" on stderr,
# no partial CSV, within seconds. Job control (`set -m`) gives the job SIGINT as a terminal
# would: without it a script's `&` starts the job with SIGINT ignored, and Python keeps that.
set -m
run busdyn sweep --threads 2 --steps 200 --out interrupted.csv >interrupted.txt 2>interrupted.err &
pid=$!
set +m
sleep 1
t0=$(date +%s)
kill -INT -- "-$pid"
status=0
wait "$pid" || status=$?
t1=$(date +%s)
[ "$status" -eq 130 ] || fail "busdyn sweep stopped by SIGINT exited $status, not 130"
grep -q "^busdyn: interrupted" interrupted.err || fail "no 'busdyn: interrupted' after SIGINT"
[ ! -e interrupted.csv ] || fail "the interrupted sweep wrote its CSV"
[ $((t1 - t0)) -le 5 ] || fail "busdyn sweep took $((t1 - t0)) s to stop after SIGINT"
run busdyn road generate | head -1 >/dev/null
run "$work/venv/bin/python" -c "
import busdyn
m = busdyn.simulate().metrics()
assert m['front_axle_load']['dlc'] > 0, m
print(f'import busdyn: a_w {m[\"comfort\"][\"aw\"]:.4f} m/s^2')
"
echo "test_wheel.sh: the wheel carries the CLI and the module; sweep CSV byte-identical; Ctrl-C ok"
