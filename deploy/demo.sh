#!/usr/bin/env bash
# The main job: installs, builds and runs the demo on the simulated plant, loopback only.
# 1. The kinematics workspace report of the default platform.
# 2. The thesis' 200 mm circle tracked by the platform controller (runs/demo/circle/).
# 3. The whole system over DDS: teleop-slave with its simulated vehicle, teleop-master driving
#    it as the scripted operator of deploy/scenarios/demo.yaml (drive off, a turn, the van the
#    supervisor stops for, an emergency stop) while its simulated platform follows the
#    vehicle's motion cues, and teleop-spy measuring the vehicle-state stream. It ends by
#    itself; the logs are in runs/demo/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
deploy/install-deps.sh
if [[ -x ../shared/tools/net-guard ]]; then ../shared/tools/net-guard || true; fi
deploy/build.sh default

bin=build/default
run=runs/demo
scenario=deploy/scenarios/demo.yaml
domain=42
mkdir -p "$run"

echo "== 1. Workspace of the default platform"
$bin/master/teleop-master kinematics workspace --table
echo
echo "== 2. The 200 mm circle on the simulated platform"
$bin/master/teleop-master run --motion circle --duration 12 --out "$run/circle"
echo
echo "== 3. The operator drives the simulated vehicle over DDS and feels it"
# The slave waits for the master's first safe command; the master homes its platform,
# engages, and then plays the scenario's timeline as the operator.
$bin/slave/teleop-slave --sim --dds --domain "$domain" --scenario "$scenario" --duration 45 \
  --log "$run/slave.csv" > "$run/slave.log" 2>&1 &
slave_pid=$!
$bin/spy/teleop-spy --domain "$domain" hz vehicle_state --duration 20 > "$run/spy.log" 2>&1 &
spy_pid=$!
status=0
$bin/master/teleop-master drive --domain "$domain" --driver-scenario "$scenario" --duration 40 \
  > "$run/master.log" 2>&1 || status=$?
wait "$spy_pid" || true
wait "$slave_pid" || status=$?
echo "-- master (teleop-master drive):"
cat "$run/master.log"
echo "-- vehicle (teleop-slave):"
cat "$run/slave.log"
echo "-- DDS (teleop-spy hz vehicle_state, last windows):"
tail -n 3 "$run/spy.log"
echo
echo "Logs: $run/ (slave.csv: every cycle's decoded CAN values; circle/: CSV and plots)"
exit "$status"
