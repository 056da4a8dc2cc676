#!/usr/bin/env bash
# Configures and builds teleop with a CMake preset (default: "default"; also "debug", "ci").
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
preset="${1:-default}"
cmake --preset "$preset"
cmake --build --preset "$preset" --parallel "$(nproc)"
