#!/bin/bash
# Runs inside user-mode Linux (see CMakeLists.txt): teleop-slave and teleop-vehicle-sim as two
# processes on vcan0 drive the slave_drive scenario; candump records the bus; cansend injects
# corrupt and replayed frames and the supervisor reacts.
#   slave_vehicle_test.sh TELEOP_SLAVE TELEOP_VEHICLE_SIM SCENARIO SLAVE_YAML [OUT_DIR]
# With OUT_DIR, the drive's candump log and the slave's CSV are left there (drive.candump.log,
# drive.csv) for the DBC cross-check on the host (slave_dbc_crosscheck.py).
# Every run ends by itself (--duration); waits for a condition are bounded polls.
set -euo pipefail
slave=$1
vehicle_sim=$2
scenario=$3
out_dir=${5:-}
bus=vcan0
work=$(mktemp -d)
trap 'kill "${candump_pid:-}" 2> /dev/null || true; rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# Every CAN timeout stretched on both sides (see stretched_slave_config).
timeout_scale=20
slave_yaml=$work/slave.yaml
stretched_slave_config "$4" "$slave_yaml" "$timeout_scale"
# Its own fail: with every process's output, which is what tells why in a guest.
fail() { echo "FAIL: $*"; for f in "$work"/*.out; do echo "--- $f"; cat "$f"; done; exit 1; }


# start_run NAME DURATION_S [SLAVE_ARGS...]: the emulator, then the slave, both on vcan0. The
# slave ends by itself after DURATION_S; the emulator, which may have started seconds earlier
# (a process starts slowly here), would end by itself much later, and finish_run ends it with
# SIGTERM once the slave is done (it then prints its summary as at the end of a run).
start_run() {
  local name=$1 duration=$2; shift 2
  timeout 120 "$vehicle_sim" --can "$bus" --scenario "$scenario" --duration "$((duration + 60))" \
    --timeout-scale "$timeout_scale" --priority 0 > "$work/$name.sim.out" 2>&1 &
  sim_pid=$!
  wait_for_line "$work/$name.sim.out" "teleop-vehicle-sim: on" 800 || fail "$name: the emulator did not start"
  timeout 120 "$slave" --config "$slave_yaml" --can "$bus" --scenario "$scenario" \
    --duration "$duration" --priority 0 "$@" > "$work/$name.slave.out" 2>&1 &
  slave_pid=$!
}
finish_run() {
  local name=$1
  wait "$slave_pid" || fail "$name: teleop-slave exited non-zero"
  kill -TERM "$sim_pid"
  wait "$sim_pid" || fail "$name: teleop-vehicle-sim exited non-zero"
  echo "=== $name"; cat "$work/$name.slave.out" "$work/$name.sim.out"
}
end_line() { grep -F "teleop-slave: end" "$work/$1.slave.out"; }

# 1. The drive: accelerate, S-bend, brake to a standstill, drive on into an obstacle stop.
# A large socket buffer: candump must keep up with the whole bus while the guest stalls.
candump -L -r 8388608 "$bus" > "$work/drive.candump.log" &
candump_pid=$!
start_run drive 24 --log "$work/drive.csv"
finish_run drive
kill "$candump_pid"; wait "$candump_pid" 2> /dev/null || true; candump_pid=
end_line drive | grep -qF "mode=obstacle_stop stop_cause=obstacle faults=none" ||
  fail "drive: did not end in a fault-free obstacle stop"
grep -qF "mode driving" "$work/drive.slave.out" || fail "drive: never armed"
# No CRC errors on a clean bus. Frames the kernel drops while a process stalls show as counter
# jumps (wrong_sequence; a run of exactly 14 lost frames even as a repeat), which are tolerated.
grep -qF "e2e_errors=0 " "$work/drive.slave.out" || fail "drive: E2E errors on a clean bus"
# The vehicle stands still at the wall (face at x = 44 m; the bumper is 1.95 m ahead of x).
# That it stops short of it is asserted in simulated time (slave_vehicle_tests): here a loaded
# host stalls either process for up to 0.3 s, beyond the supervisor's 0.2 s reaction budget,
# and the stop may end a few centimetres late. It must never drive on through the wall.
# (No process substitution: the guest has no /dev/fd.)
read -r x speed <<< "$(sed -n 's/.*end t=.* x_m=\([-0-9.]*\) .* speed_mps=\([-0-9.]*\) .*/\1 \2/p' \
  "$work/drive.sim.out")"
awk -v x="$x" -v v="$speed" 'BEGIN { exit !(x > 30 && x + 1.95 < 44.3 && v < 0.05 && v > -0.05) }' ||
  fail "drive: vehicle at x=$x m, speed $speed m/s"
# The bus carried every message of the protocol (for the DBC cross-check).
for id in 101 102 103 181 182 183 184 185 186 187 190 191 701 702 703 704 705 706; do
  grep -qE " $bus $id#" "$work/drive.candump.log" || fail "drive: candump never saw $id"
done
gap=$(awk -v x="$x" 'BEGIN { printf "%.2f", 44 - (x + 1.95) }')
if [[ -n $out_dir ]]; then cp "$work/drive.candump.log" "$work/drive.csv" "$out_dir/"; fi
echo "drive: obstacle stop with the bumper $gap m from the wall; candump recorded $(wc -l < "$work/drive.candump.log") frames"

# 2. The link loss: the driver's samples stop at 5 s; a controlled stop, not a fault.
start_run link_loss 9 --link-loss-at 5
finish_run link_loss
end_line link_loss | grep -qF "mode=stopping stop_cause=link_loss faults=none" ||
  fail "link_loss: did not end in a link-loss stop"
grep -qE "teleop-vehicle-sim: end .* speed_mps=-?0\.0[0-4]" "$work/link_loss.sim.out" ||
  fail "link_loss: the vehicle did not stop"

# 3. Corrupt frames: four steering fault reports made by hand (the steering ECU sends none
# while healthy, so nothing good comes between them). In all but one of the 256 epochs the
# CRC fails; in that one the first sets the counter's reference and the next three repeat it.
# Either way -> an E2E fault stop.
start_run corrupt 8
wait_for_line "$work/corrupt.slave.out" "mode driving" 800 || fail "corrupt: never armed"
for _ in 1 2 3 4; do cansend "$bus" 082#0000000000000000; done
finish_run corrupt
end_line corrupt | grep -qF "mode=fault_stop stop_cause=fault faults=e2e:steering" ||
  fail "corrupt: no E2E fault stop"

# 4. Replayed frames: the steering ECU's last heartbeat, captured by candump, sent six times
# more: copies of a frame of its epoch (repeated or stale) or of an epoch now over (a CRC
# failure), none of them new data, and more than the good heartbeats between them -> an E2E
# fault stop.
start_candump "$bus" "$work/replay.candump.log"
start_run replay 8
wait_for_line "$work/replay.slave.out" "mode driving" 800 || fail "replay: never armed"
kill "$candump_pid"; wait "$candump_pid" 2> /dev/null || true; candump_pid=
heartbeat=$(grep -F " $bus 702#" "$work/replay.candump.log" | tail -n 1 | cut -d' ' -f3)
[[ -n $heartbeat ]] || fail "replay: candump recorded no steering heartbeat"
for _ in 1 2 3 4 5 6; do cansend "$bus" "$heartbeat"; done
finish_run replay
end_line replay | grep -qF "mode=fault_stop stop_cause=fault faults=e2e:steering" ||
  fail "replay: no E2E fault stop"
# Each copy counted: as a CRC failure, a repeat or a stale counter.
read -r errors repeats stale <<< "$(sed -n \
  's/.* e2e_errors=\([0-9]*\) repeated=\([0-9]*\) stale=\([0-9]*\) .*/\1 \2 \3/p' \
  "$work/replay.slave.out")"
[[ -n $errors && $((errors + repeats + stale)) -ge 6 ]] ||
  fail "replay: the slave counted ${errors:-no} errors, ${repeats:-no} repeats and ${stale:-no} stale frames, not 6"
echo "slave and vehicle emulator on $bus: ok"
