#!/bin/bash
# Runs inside user-mode Linux (see CMakeLists.txt): teleop-slave and teleop-vehicle-sim as two
# processes on vcan0, and what else a bus may carry.
#   can_inputs_test.sh TELEOP_SLAVE TELEOP_VEHICLE_SIM SCENARIO SLAVE_YAML
# One run (a process starts slowly in the guest): candump captures the wheel speeds while the
# vehicle stands; then, while it drives,
# 1. a flood of random extended ids (cangen, a bounded count; none is the protocol's: counted,
#    no reaction) and error frames (cansend of CAN_ERR_FLAG frames, which vcan delivers to
#    sockets that ask for them: warning, passive, a protocol/ACK error, active again; counted,
#    no reaction);
# 2. canplayer replays the capture beside the sensor: every replayed frame fails its CRC (its
#    epoch is over, whatever its counter), none is taken, and the failures between the
#    sensor's good frames add up to an E2E fault stop;
# 3. a flood of random standard ids other than the wheel speeds' (counted; the few that hit a
#    protocol id fail their length or CRC), bus-off (latched) and the controller's restart.
# The summary's counts are checked at the end.
# The slave and the emulator end with SIGTERM after the steps (or by themselves after a
# bounded --duration); waits are bounded polls; cangen and canplayer end by
# themselves (a count, a finite log).
set -euo pipefail
slave=$1
vehicle_sim=$2
scenario=$3
bus=vcan0
work=$(mktemp -d)
trap 'kill "${candump_pid:-}" 2> /dev/null || true; rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
# Every CAN timeout stretched on both sides (see stretched_slave_config), to the most the
# configuration allows; the counter rules and the error frames this test is about are not.
timeout_scale=20
slave_yaml=$work/slave.yaml
stretched_slave_config "$4" "$slave_yaml" "$timeout_scale"
fail() { echo "FAIL: $*"; for f in "$work"/*.out "$work"/*.json; do echo "--- $f"; cat "$f"; done; exit 1; }

# start_run NAME: the emulator, then the slave with a summary, both on vcan0. The slave would
# end by itself after 60 s; finish_run ends it (and then the emulator) with SIGTERM once the
# test's steps are done, whatever the guest's pace, and the slave writes its summary then.
start_run() {
  local name=$1
  timeout 100 "$vehicle_sim" --can "$bus" --scenario "$scenario" --duration 80 \
    --timeout-scale "$timeout_scale" --priority 0 > "$work/$name.sim.out" 2>&1 &
  sim_pid=$!
  wait_for_line "$work/$name.sim.out" "teleop-vehicle-sim: on" 800 || fail "$name: the emulator did not start"
  timeout 100 "$slave" --config "$slave_yaml" --can "$bus" --scenario "$scenario" \
    --duration 60 --priority 0 --summary "$work/$name.json" > "$work/$name.slave.out" 2>&1 &
  slave_pid=$!
}
finish_run() {
  local name=$1
  kill -TERM "$slave_pid"
  wait "$slave_pid" || fail "$name: teleop-slave exited non-zero"
  kill -TERM "$sim_pid"
  wait "$sim_pid" || fail "$name: teleop-vehicle-sim exited non-zero"
  echo "=== $name"; cat "$work/$name.slave.out"
  python3 -c 'import json, sys; print(json.dumps(json.load(open(sys.argv[1]))["can_inputs"]))' \
    "$work/$name.json"
}
# expect NAME EXPRESSION WHAT [EXPRESSION WHAT ...]: fails unless every Python expression
# over the run's summary `s` (and its can_inputs `c`) is true; one interpreter for all (a
# process start is slow in the guest).
expect() {
  local name=$1; shift
  local failed
  failed=$(python3 -c '
import json, sys
s = json.load(open(sys.argv[1])); c = s["can_inputs"]
args = sys.argv[2:]
for expression, what in zip(args[0::2], args[1::2]):
    if not eval(expression):
        print(what + " (" + expression + ")")
' "$work/$name.json" "$@") || fail "$name: cannot read the summary"
  [[ -z $failed ]] || fail "$name: $failed"
}

start_candump "$bus" "$work/capture.log"
start_run run
wait_for_line "$work/run.slave.out" "mode driving" 800 || fail "never armed"
kill "$candump_pid"; wait "$candump_pid" 2> /dev/null || true; candump_pid=
grep -F " $bus 185#" "$work/capture.log" > "$work/replay.log" || true
captured=$(wc -l < "$work/replay.log")
[[ $captured -ge 20 ]] || fail "captured only $captured wheel-speed frames"

# 1. Random extended ids and error frames: CAN_ERR_CRTL (0x004) with data[1] = RX_WARNING
# (0x04), RX_PASSIVE (0x10); a protocol error (0x008) with an ACK error (0x020); CAN_ERR_CRTL
# with ACTIVE (0x40). The bus still works: no stop.
extended_count=500
cangen "$bus" -e -g 1 -n "$extended_count" -I r -L 8 -D r
for frame in 20000004#0004000000000000 20000004#0010000000000000 20000028#0000000000000000 \
             20000004#0040000000000000; do
  cansend "$bus" "$frame"
done
# 2. The replay, once the vehicle rolls (the throttle opens 1 s after arming).
sleep 1.5
grep -qF "mode fault_stop" "$work/run.slave.out" && fail "a fault stop before the replay"
canplayer -I "$work/replay.log"
wait_for_line "$work/run.slave.out" "mode fault_stop" 200 || fail "the replay did not stop the vehicle"
# 3. Random standard ids: about 24 in 2048 are the protocol's and carry random bytes (a wrong
# length or CRC, never new data). Not the wheel speeds' id, so that its CRC failures are the
# replay's alone. Then CAN_ERR_BUSOFF (0x040) and CAN_ERR_RESTARTED (0x100).
standard_count=500
python3 -c '
import random, sys
bus, count, path = sys.argv[1], int(sys.argv[2]), sys.argv[3]
with open(path, "w") as log:
    written = 0
    while written < count:
        frame_id = random.randrange(0x800)
        if frame_id == 0x185:
            continue
        log.write("(%d.000000) %s %03X#%s\n" % (written, bus, frame_id, random.randbytes(8).hex().upper()))
        written += 1
' "$bus" "$standard_count" "$work/flood.log"
canplayer -t -g 1 -I "$work/flood.log"
cansend "$bus" 20000040#0000000000000000
wait_for_line "$work/run.slave.out" "bus_off" 200 || fail "bus-off was not latched"
cansend "$bus" 20000100#0000000000000000
sleep 0.5  # for the slave to read it before SIGTERM
finish_run run
grep -F "teleop-slave: end" "$work/run.slave.out" | grep -qF "mode=fault_stop stop_cause=fault" ||
  fail "no fault stop"
# Every replayed frame failed its CRC: the wheel speeds' CRC failures are exactly the replay's
# frames (the sensor's own frames pass on vcan, and no flood frame has that id), so none of
# them was taken as new data.
expect run \
  "s['stops'][0]['cause'] == 'fault' and s['stops'][0]['faults'] == 'e2e:sensor'" \
    "the first stop is not the sensor's E2E fault" \
  "c['by_message']['WheelSpeeds']['crc'] == $captured" \
    "not every one of the $captured replayed frames failed its CRC" \
  "c['by_message']['WheelSpeeds']['used'] > 100" "the sensor's own wheel speeds were not used" \
  "'bus_off' in s['faults_latched_during_run']" "bus-off was not latched" \
  "$extended_count + $standard_count * 0.97 <= c['unknown_ids'] <= $extended_count + $standard_count" \
    "the flood's unknown ids are not counted" \
  "c['error_frames']['total'] == 6" "not six error frames" \
  "(c['error_frames']['controller'], c['error_frames']['protocol'], c['error_frames']['no_ack']) == (3, 1, 1)" \
    "the error frames' classes" \
  "(c['error_frames']['bus_off'], c['error_frames']['restarted']) == (1, 1)" \
    "bus-off and restart error frames" \
  "c['bus_state_changes'] == {'warning': 1, 'passive': 1, 'bus_off': 1, 'restarted': 1}" \
    "the bus state changes"
echo "can inputs on $bus: flood, error frames and replay ($captured replayed frames, none taken): ok"
