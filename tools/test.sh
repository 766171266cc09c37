#!/usr/bin/env bash
# The README's test command: install atstar and its test dependencies into a
# virtual environment, build and run the C++ unit tests (ctest), check the
# typing (mypy.stubtest, mypy), build the documentation site (mkdocs build
# --strict), then run the Python tests (pytest), the ROS 2 ones over real DDS
# included (ATSTAR_REQUIRE_ROS2=1). Exits non-zero on any failure.
#
# The extension and the C++ unit tests are built once, in build/ci (pip's wheel build, with the
# tests and warnings-as-errors switched on), and the Python tests run on two workers
# (pytest-xdist); each stage prints how long it took.
#
#   bash tools/test.sh            # everything
#   ATSTAR_VENV=/path bash tools/test.sh   # another environment folder
#   ATSTAR_PYTEST_WORKERS=0 bash tools/test.sh   # the Python tests in one process
set -euo pipefail
cd "$(dirname "$0")/.."

PY=${PYTHON:-python3}
VENV=${ATSTAR_VENV:-.venv}
BUILD=build/ci
STAGE_START=
stage() {  # the time the last stage took, then the next stage's title
  [ -n "$STAGE_START" ] && echo "   ($((SECONDS - STAGE_START)) s)"
  STAGE_START=$SECONDS
  echo "== $1"
}

if [ ! -x "$VENV/bin/python" ]; then
  stage "a virtual environment in $VENV"
  "$PY" -m venv "$VENV"
fi
VENV=$(cd "$VENV" && pwd)
VPY="$VENV/bin/python"

stage "installing atstar[test,ros2,docs] into $VENV (ROS 2 Jazzy's wheels where they exist: Linux x86_64, CPython 3.10-3.14), the C++ unit tests built beside the extension in $BUILD"
"$VPY" -m pip install --disable-pip-version-check -q -C build-dir="$BUILD" -C cmake.define.ATSTAR_BUILD_TESTS=ON \
  -C cmake.define.ATSTAR_WARNINGS_AS_ERRORS=ON ".[test,ros2,docs]"
# The ROS 2 tests must run here: one that skips fails, unless this platform has no ROS 2 wheels (the tests say so).
export ATSTAR_REQUIRE_ROS2=1

stage "C++ unit tests (ctest), built with the extension"
CMAKE="$VENV/bin/cmake"
[ -x "$CMAKE" ] || CMAKE=cmake
CTEST="$VENV/bin/ctest"
[ -x "$CTEST" ] || CTEST=ctest
"$CTEST" --test-dir "$BUILD" --output-on-failure

stage "C++ unit tests under AddressSanitizer + UndefinedBehaviorSanitizer (ctest), and the libFuzzer targets, one clang build"
if ! command -v clang++ >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq clang >/dev/null
  else
    echo "libFuzzer needs clang: install Debian's clang (apt-get install clang) or run as root" >&2
    exit 1
  fi
fi
# One build for both: the core, the unit tests and the fuzz targets under ASan + UBSan (the core also
# carries the fuzzer's coverage instrumentation, which the unit tests do not mind).
"$CMAKE" -S . -B build/checked -G Ninja -DCMAKE_MAKE_PROGRAM="$VENV/bin/ninja" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DATSTAR_BUILD_PYTHON=OFF -DATSTAR_BUILD_TESTS=ON -DATSTAR_SANITIZE=ON \
  -DATSTAR_FUZZ=ON -DPython_EXECUTABLE="$VPY" >/dev/null
"$CMAKE" --build build/checked -j 2
"$CTEST" --test-dir build/checked --output-on-failure

stage "libFuzzer: A* and thinning, ${ATSTAR_FUZZ_SECONDS:-60} s each, side by side (one core each), from the corpus in tests/fuzz/corpus"
fuzz() {  # one target for its time; its status is the fuzzer's own, its log kept when it fails
  local target=$1 fresh rc=0
  fresh=$(mktemp -d)  # new inputs go here; the corpus in the repo stays as it is
  build/checked/tests/fuzz/fuzz_$target -max_total_time="${ATSTAR_FUZZ_SECONDS:-60}" -print_final_stats=1 \
    "$fresh" tests/fuzz/corpus/$target > "$fresh.log" 2>&1 || rc=$?
  grep -E "^(Done|stat::number_of_executed_units)|ERROR|SUMMARY" "$fresh.log" | sed "s/^/fuzz_$target: /" || true
  if [ "$rc" -ne 0 ]; then
    echo "fuzz_$target found a failure (exit $rc): see $fresh.log" >&2
    return 1
  fi
  rm -f "$fresh.log"
  rm -rf "$fresh"
}
# libFuzzer runs on one thread: the two targets side by side each get a core and their full time
fuzz astar & astar_pid=$!
fuzz thinning & thinning_pid=$!
failed=0
wait "$astar_pid" || failed=1
wait "$thinning_pid" || failed=1
[ "$failed" -eq 0 ] || exit 1

stage "typing and lint: the stub of atstar._core against the module, mypy on python/atstar, ruff"
"$VPY" -m mypy.stubtest atstar._core --allowlist tools/stubtest-allowlist.txt
"$VPY" -m mypy
"$VENV/bin/ruff" check python tests benchmarks docs/hooks

stage "the documentation site (mkdocs build --strict: no warning, every page in the navigation, the API from the docstrings)"
NO_MKDOCS_2_WARNING=1 "$VPY" -m mkdocs build --strict --quiet --site-dir build/site

WORKERS=${ATSTAR_PYTEST_WORKERS:-2}
stage "Python tests (pytest, $WORKERS workers)"
if [ "$WORKERS" = 0 ]; then
  "$VPY" -m pytest "$@"
else
  "$VPY" -m pytest -n "$WORKERS" "$@"
fi
stage "done in $((SECONDS / 60)) min $((SECONDS % 60)) s"
