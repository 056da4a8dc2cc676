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
# Run on purpose, not here (docs/testing.md): the load drives (label load; under both cores'
# load a drive can still end in a false link-loss stop) and the three-minute soak (label soak,
# alone on the host: ctest -L soak, or deploy/soak.sh MINUTES).
ctest --preset ci --parallel 2 --label-exclude 'load|soak'
# Each libFuzzer target for 15 s on its committed corpus, two at a time (tests/fuzz/README.md).
cmake --preset fuzz
cmake --build --preset fuzz --parallel 2
ctest --preset fuzz
