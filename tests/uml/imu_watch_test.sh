#!/bin/bash
# Runs inside user-mode Linux (see CMakeLists.txt): teleop-slave as a real vehicle for a master
# (--can vcan0 --dds) beside teleop-vehicle-sim, whose IMU sends on its own 100 Hz clock. Each
# IMU frame wakes the slave's loop (its IMU watch) for a cycle at once, so that the vehicle
# state leaves with the frame: the summary's imu_frame_to_vehicle_state counts every state and
# the watch heard the frames. The same run without DDS (nothing to hear the state, no watch)
# reads the frames in the 200 Hz cycles. Both runs' latencies are printed, not asserted (the
# guest is one slow virtual CPU; the figures are for reading, the benchmark's are the targets).
#   imu_watch_test.sh TELEOP_SLAVE TELEOP_VEHICLE_SIM SCENARIO DOMAIN
set -euo pipefail
slave=$1
vehicle_sim=$2
scenario=$3
domain=$4
bus=vcan0
work=$(mktemp -d)
trap 'kill "${sim_pid:-}" "${slave_pid:-}" 2> /dev/null || true; rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
show() { for f in "$work"/*.out "$work"/*.json; do echo "--- $f"; cat "$f"; done; }

# run NAME SLAVE_ARGS...: the emulator, then the slave for 6 s (ended by SIGTERM once it has
# run long enough, or by itself), its summary in NAME.json.
run() {
  local name=$1; shift
  timeout 60 "$vehicle_sim" --can "$bus" --scenario "$scenario" --duration 40 --priority 0 \
    > "$work/$name.sim.out" 2>&1 &
  sim_pid=$!
  wait_for_line "$work/$name.sim.out" "teleop-vehicle-sim: on" 800 ||
    { show; fail "$name: the emulator did not start"; }
  timeout 60 "$slave" --can "$bus" --priority 0 --duration 30 --summary "$work/$name.json" "$@" \
    > "$work/$name.slave.out" 2>&1 &
  slave_pid=$!
  wait_for_line "$work/$name.slave.out" "CAN interface $bus" 1200 ||
    { show; fail "$name: the slave did not start"; }
  sleep 6
  kill -TERM "$slave_pid"
  wait "$slave_pid" || { show; fail "$name: teleop-slave exited non-zero"; }
  slave_pid=
  kill -TERM "$sim_pid"
  wait "$sim_pid" || true
  sim_pid=
}
latency() {
  python3 -c 'import json, sys; print(json.dumps(json.load(open(sys.argv[1]))["imu_frame_to_vehicle_state"]))' "$1"
}

run watched --dds --domain "$domain"
frames=$(sed -n 's/^teleop-slave: imu_watch frames=\([0-9]*\)$/\1/p' "$work/watched.slave.out")
[[ -n $frames ]] || { show; fail "the slave over DDS on a real bus reports no IMU watch"; }
states=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["imu_frame_to_vehicle_state"]["samples"])' "$work/watched.json")
# 6 s of a 100 Hz IMU (two ids each): hundreds; fewer than 100 states means the frames were
# not decoded, or not heard.
(( states >= 100 )) || { show; fail "only $states vehicle states from IMU frames"; }
(( frames >= states )) || { show; fail "the watch heard $frames IMU frames for $states states"; }
echo "ok: watched: $states states from IMU frames, $frames IMU frames heard"
echo "imu frame -> vehicle state, watched (ms): $(latency "$work/watched.json")"

run cycles --scenario "$scenario"
grep -q "imu_watch" "$work/cycles.slave.out" && { show; fail "a slave without DDS watches the IMU"; }
echo "imu frame -> vehicle state, cycles only (ms): $(latency "$work/cycles.json")"
echo "PASS"
