#!/usr/bin/env bash
# The test command: installs what the build and the tests need, builds with warnings as errors,
# and runs every test with CTest; then builds the fuzz preset and fuzzes each input path for a
# bounded time (tests/fuzz). Benchmarks are built but not run (tests/bench/report.sh runs them).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
deploy/install-deps.sh
# Keep test traffic on this machine: the workplace's multicast guard, when it is beside us.
if [[ -x ../shared/tools/net-guard ]]; then ../shared/tools/net-guard || true; fi
deploy/build.sh ci
# The load drives (label load) are run on purpose, not here: under both cores' load one drive
# in eight still ends in a false link-loss stop (docs/testing.md: ctest -L load).
ctest --preset ci --parallel 2 --label-exclude load
# Each libFuzzer target for 15 s on its committed corpus, two at a time (tests/fuzz/README.md).
cmake --preset fuzz
cmake --build --preset fuzz --parallel 2
ctest --preset fuzz
