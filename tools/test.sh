#!/usr/bin/env bash
# The README's test command: install atstar and its test dependencies into a
# virtual environment, build and run the C++ unit tests (ctest), check the
# typing (mypy.stubtest, mypy), then run the Python tests (pytest). Exits
# non-zero on any failure.
#
#   bash tools/test.sh            # everything
#   ATSTAR_VENV=/path bash tools/test.sh   # another environment folder
set -euo pipefail
cd "$(dirname "$0")/.."

PY=${PYTHON:-python3}
VENV=${ATSTAR_VENV:-.venv}
BUILD=build/cpp-tests

if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV"
fi
VENV=$(cd "$VENV" && pwd)
VPY="$VENV/bin/python"

echo "== installing atstar[test] into $VENV"
"$VPY" -m pip install --disable-pip-version-check -q ".[test]"

echo "== C++ core and unit tests (ctest)"
CMAKE="$VENV/bin/cmake"
[ -x "$CMAKE" ] || CMAKE=cmake
CTEST="$VENV/bin/ctest"
[ -x "$CTEST" ] || CTEST=ctest
"$CMAKE" -S . -B "$BUILD" -G Ninja -DCMAKE_MAKE_PROGRAM="$VENV/bin/ninja" \
  -DATSTAR_BUILD_PYTHON=OFF -DATSTAR_BUILD_TESTS=ON -DATSTAR_WARNINGS_AS_ERRORS=ON \
  -DPython_EXECUTABLE="$VPY" >/dev/null
"$CMAKE" --build "$BUILD" -j 2
"$CTEST" --test-dir "$BUILD" --output-on-failure

echo "== typing: the stub of atstar._core against the module, and mypy on python/atstar"
"$VPY" -m mypy.stubtest atstar._core --allowlist tools/stubtest-allowlist.txt
"$VPY" -m mypy

echo "== Python tests (pytest)"
"$VPY" -m pytest "$@"
