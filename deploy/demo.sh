#!/usr/bin/env bash
# The main job: installs, builds and runs the demo. Until the full teleoperation demo exists
# (issue 7), it shows what runs today on the simulated plant: the kinematics workspace report
# of the default platform, then the thesis' 200 mm circle tracked by the platform controller
# on the simulated platform, with its CSV and plots in runs/demo-circle.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
deploy/install-deps.sh
if [[ -x ../shared/tools/net-guard ]]; then ../shared/tools/net-guard || true; fi
deploy/build.sh default
build/default/master/teleop-master kinematics workspace --table
echo
build/default/master/teleop-master run --motion circle --duration 12 --out runs/demo-circle
