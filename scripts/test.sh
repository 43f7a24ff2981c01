#!/usr/bin/env bash
# Every test of busdyn: formatting and lints, the Rust test suites, then the Python package
# built into a fresh virtual environment and its pytest suite. Needs only cargo and python3.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --quiet -- -D warnings
echo "== cargo test"
cargo test --workspace --release
echo "== python package"
bash scripts/test_python.sh
