#!/usr/bin/env bash
# The main job: installs, builds and runs the demo. Until the teleoperation demo exists, this
# is the kinematics workspace report of the default platform.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
deploy/install-deps.sh
if [[ -x ../shared/tools/net-guard ]]; then ../shared/tools/net-guard || true; fi
deploy/build.sh default
build/default/master/teleop-master kinematics workspace --table
