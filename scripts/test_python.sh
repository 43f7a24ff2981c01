#!/usr/bin/env bash
# The Python package's tests, from nothing but python3 and cargo: a fresh virtual environment
# (default .venv in the repository; override with BUSDYN_VENV=DIR or the first argument), the
# build and test tools from PyPI, the busdyn wheel built in release mode and installed into it,
# the busdyn CLI (release) for the parity tests, then black --check, mypy --strict, stubtest,
# pytest on tests/ and the package's doctests, and finally the wheel on its own in a second
# environment without cargo or rustc (scripts/test_wheel.sh).
#
# Environment: PYTHON (interpreter for the venv, default python3), BUSDYN_VENV (venv folder).
# Any extra arguments after the venv folder are passed to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

if [ -n "${BUSDYN_VENV:-}" ]; then
    venv="$BUSDYN_VENV"
elif [ "$#" -gt 0 ]; then
    venv="$1"
    shift
else
    venv=.venv
fi
python="${PYTHON:-python3}"
start=$SECONDS

echo "== fresh virtual environment: $venv"
if [ -e "$venv" ] && [ ! -f "$venv/pyvenv.cfg" ]; then
    echo "test_python.sh: $venv exists and is not a virtual environment; not removing it" >&2
    exit 1
fi
rm -rf "$venv"
"$python" -m venv "$venv"
py="$venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check \
    "maturin>=1.16,<2" numpy pytest scipy mypy black "dask[distributed]" pyarrow html5lib

echo "== busdyn wheel (maturin, release)"
wheels="$root/target/wheels-test"
rm -rf "$wheels"
"$venv/bin/maturin" build --release --interpreter "$py" --out "$wheels"
wheel="$(ls "$wheels"/busdyn-*.whl)"
"$py" -m pip install --quiet --disable-pip-version-check "$wheel"

echo "== busdyn CLI (release) for the parity tests"
cargo build --release -p busdyn-cli
target_dir="${CARGO_TARGET_DIR:-target}"
case "$target_dir" in /*) ;; *) target_dir="$root/$target_dir" ;; esac
export BUSDYN_CLI="$target_dir/release/busdyn"

echo "== black --check (python/, tests/, benches/)"
"$py" -m black --check --quiet python tests benches
echo "== mypy --strict (python/ and tests/)"
"$py" -m mypy
echo "== stubtest (busdyn/_core.pyi against the built extension)"
"$py" -m mypy.stubtest busdyn._core --allowlist python/stubtest-allowlist.txt

echo "== pytest"
# Run from the repository root: tests/ import the installed wheel (there is no busdyn/ here).
status=0
"$py" -m pytest -p no:cacheprovider tests "$@" || status=$?
if [ "$status" -eq 5 ]; then
    echo "test_python.sh: pytest collected no tests" >&2
    exit 1
fi
if [ "$status" -eq 0 ]; then
    echo "== doctests of the installed package"
    (cd "$venv" && "$root/$py" -m pytest -p no:cacheprovider -q --doctest-modules --pyargs busdyn) \
        || status=$?
fi
if [ "$status" -eq 0 ]; then
    bash scripts/test_wheel.sh "$wheel" "$BUSDYN_CLI" || status=$?
fi
echo "test_python.sh: exit status $status after $((SECONDS - start)) s"
exit "$status"
