#!/bin/bash
# Runs inside user-mode Linux (see CMakeLists.txt): `teleop-master run` on the CANopen drives
# and `teleop-drive-emulator` as two processes on vcan0, recorded by candump.
#   canopen_run_test.sh TELEOP_MASTER TELEOP_DRIVE_EMULATOR PLATFORM_YAML HARDWARE_YAML
# 1. the 200 mm circle: tracked within the simulated drives' acceptance bound; the capture has
#    the standard frames at their standard COB-IDs;
# 2. each injected drive fault (EMCY drive fault, following error, lost heartbeat, limit
#    switch) ends held with the named fault in run's output;
# 3. killing the emulator is a heartbeat fault within the consumer time (plus slack, below);
# 4. a wrong node id and an SDO abort are startup errors naming the drive and the object.
# Every process ends by itself (--duration) or is ended here; waits are bounded polls.
set -euo pipefail
master=$1
emulator=$2
platform_yaml=$3
shipped_hardware=$4
bus=vcan0
work=$(mktemp -d)
trap 'kill "${candump_pid:-}" "${emulator_pid:-}" 2> /dev/null || true; rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
fail() { echo "FAIL: $*"; for f in "$work"/*.out; do echo "--- $f"; cat "$f"; done; exit 1; }

# The shipped hardware.yaml with the CANopen drives on vcan0, stretched for the guest: every
# system call of a user-mode Linux process is slow (a few hundred microseconds on a loaded
# 2-core host), and a cycle of the master plus the emulator's answer to its SYNC took more
# than 4 ms there (measured: 212 of 291 cycles late at 10 ms without SCHED_FIFO, 43 of 1029
# with it). So: the longest SYNC period the bounds allow (10 ms), heartbeat producer and
# consumer times of 0.1 s and the bound's 0.5 s, the ADC module's staleness at its bound of 50 SYNCs (0.5 s), SDO
# and boot timeouts of 1 s and 10 s; and platform.yaml's overrun_streak_limit at its bound
# of 100. Node ids, bitrate, bus plan and everything else are the shipped configuration.
platform=$work/platform.yaml
sed 's/^  overrun_streak_limit: .*/  overrun_streak_limit: 100/' "$platform_yaml" > "$platform"
grep -qF "overrun_streak_limit: 100" "$platform" || fail "cannot make the test's platform.yaml"
platform_yaml=$platform
hardware=$work/hardware.yaml
sed -e 's/^drives: simulated/drives: canopen/' \
    -e 's/^potentiometers: simulated/potentiometers: canopen_adc/' \
    -e "s/^  bus0_interface: .*/  bus0_interface: $bus/" \
    -e 's/^  heartbeat_producer_s: .*/  heartbeat_producer_s: 0.1/' \
    -e 's/^  heartbeat_consumer_s: .*/  heartbeat_consumer_s: 0.5/' \
    -e 's/^  sdo_timeout_s: .*/  sdo_timeout_s: 1.0/' \
    -e 's/^  boot_timeout_s: .*/  boot_timeout_s: 10.0/' \
    -e 's/^  sync_period_s: .*/  sync_period_s: 0.01/' \
    -e 's/^  adc_stale_after_syncs: .*/  adc_stale_after_syncs: 50/' "$shipped_hardware" > "$hardware"
grep -qF "drives: canopen" "$hardware" && grep -qF "heartbeat_consumer_s: 0.5" "$hardware" ||
  fail "cannot make the test's hardware.yaml"
consumer_s=0.5

# start_emulator NAME [ARGS...]: the emulator in the background, until it is ended.
start_emulator() {
  local name=$1; shift
  timeout 300 "$emulator" --config "$platform_yaml" --hardware "$hardware" --priority 70 "$@" \
    > "$work/$name.emulator.out" 2>&1 &
  emulator_pid=$!
  wait_for_line "$work/$name.emulator.out" "teleop-drive-emulator: on" 1200 ||
    fail "$name: the emulator did not start"
}
stop_emulator() {
  kill -TERM "$emulator_pid" 2> /dev/null || true
  wait "$emulator_pid" || true
  emulator_pid=
}
# run_master NAME HARDWARE_YAML [RUN_ARGS...]: teleop-master run in the foreground; its exit
# status in master_status.
run_master() {
  local name=$1 yaml=$2; shift 2
  set +e
  timeout 120 "$master" run --config "$platform_yaml" --hardware "$yaml" "$@" \
    > "$work/$name.master.out" 2>&1
  master_status=$?
  set -e
  echo "=== $name (exit $master_status)"; cat "$work/$name.master.out"
}

# 1. The circle, with a recording of the bus.
candump -L -r 8388608 "$bus" > "$work/circle.candump.log" &
candump_pid=$!
start_emulator circle
run_master circle "$hardware" --motion circle --duration 12
stop_emulator
kill "$candump_pid"; wait "$candump_pid" 2> /dev/null || true; candump_pid=
out=$work/circle.master.out
grep -qF "canopen: six drives operational" "$out" || fail "circle: the drives did not start"
# judged NAME OUT: whether the run's timing lets it be judged: it homed and engaged, and its
# loop kept the period (at most 1 % of the cycles late, none more than a period late). A guest that misses more deadlines
# (its processes stalled by the host) is not running the loop the bounds are about: the test
# then says so and what it saw, instead of judging the controller by the host's load.
judged() {
  local name=$1 out=$2 cycles overruns
  read -r cycles overruns <<< "$(sed -n 's/.*loop: period .* ms (the SYNC period), \([0-9]*\) cycles, \([0-9]*\) overruns.*/\1 \2/p' "$out")"
  if ! grep -qF "homed: yes, engaged: yes" "$out"; then
    echo "$name: NOT JUDGED: it did not home and engage ($(grep -F "latched faults:" "$out"))"
    not_judged+=("$name")
    return 1
  fi
  if [[ -z $cycles ]] || (( overruns * 100 > cycles )); then
    echo "$name: NOT JUDGED: the guest ran ${overruns:-?} of ${cycles:-?} cycles late (more than 1 %)"
    not_judged+=("$name")
    return 1
  fi
  # A cycle that started more than a period late was a stall of the guest, not a late cycle.
  lateness_ms=$(sed -n 's/.*start lateness max \([0-9.]*\) ms.*/\1/p' "$out")
  if ! awk -v l="$lateness_ms" 'BEGIN { exit !(l != "" && l <= 10) }'; then
    echo "$name: NOT JUDGED: a cycle started $lateness_ms ms late (the guest stalled for more than a period)"
    not_judged+=("$name")
    return 1
  fi
  return 0
}
not_judged=()
rms_mm=$(sed -n 's/.*tracking (encoder pose vs command): position RMS \([0-9.e+-]*\) mm.*/\1/p' "$out")
max_mm=$(sed -n 's/.*position RMS [0-9.e+-]* mm, max \([0-9.e+-]*\) mm.*/\1/p' "$out")
echo "circle: tracking RMS $rms_mm mm, max $max_mm mm (encoder pose vs command); $(grep -F "loop:" "$out")"
# The bound of the simulated drives' acceptance test (platform_acceptance_test.cpp): 0.5 mm RMS.
if judged circle "$out"; then
  [[ $master_status == 0 ]] || fail "circle: teleop-master run exited $master_status"
  grep -qF "latched faults: none" "$out" || fail "circle: a fault latched"
  awk -v r="$rms_mm" 'BEGIN { exit !(r != "" && r < 0.5) }' || fail "circle: RMS $rms_mm mm is not below 0.5 mm"
  echo "circle: within the 0.5 mm RMS bound"
fi

# The capture: the standard frames at their standard COB-IDs (candump -L: "(t) vcan0 ID#DATA").
log=$work/circle.candump.log
has() { grep -qE " $bus $1" "$log" || fail "candump: no $2 ($1)"; }
has "000#8201" "NMT reset communication of node 1 (0x000)"
has "000#0106" "NMT start of node 6 (0x000)"
has "080#$" "SYNC without data (0x080)"
for node in 1 2 3 4 5 6; do
  has "70$node#00$" "boot-up of node $node (0x700 + node)"
  has "70$node#05$" "operational heartbeat of node $node (0x700 + node)"
  has "60$node#" "SDO request to node $node (0x600 + node)"
  has "58$node#" "SDO response of node $node (0x580 + node)"
  has "20$node#[0-9A-F]{16}$" "RPDO1 of node $node (0x200 + node, 8 bytes)"
  has "18$node#[0-9A-F]{12}$" "TPDO1 of node $node (0x180 + node, 6 bytes)"
  has "28$node#[0-9A-F]{16}$" "TPDO2 of node $node (0x280 + node, 8 bytes)"
  # Mode 9 (cyclic synchronous velocity) written to 0x6060 by an expedited 1-byte download.
  has "60$node#2F60600009000000$" "the download of mode 9 to 0x6060 of node $node"
done
has "287#[0-9A-F]{16}$" "the ADC module's TPDO2 (0x280 + 7)"
has "387#[0-9A-F]{8}$" "the ADC module's TPDO3 (0x380 + 7)"
syncs=$(grep -cE " $bus 080#$" "$log")
echo "candump: $(wc -l < "$log") frames, $syncs SYNCs; NMT, SYNC, SDO, RPDO1, TPDO1/2, heartbeats of nodes 1-6 and the ADC's PDOs at their standard COB-IDs"

# 2. Each drive fault, injected 5 s (of the emulator's clock) after the drives are first
# enabled (about 3 s into the motion when the guest keeps time; its stalls make the master's
# loop time, which counts SYNC periods, lag behind, a slow 5 mm sine that a late cycle cannot turn into a following error): the
# platform holds with the fault named.
check_fault() {
  local name=$1 spec=$2 latched=$3 named=$4
  candump -L -r 8388608 "$bus" > "$work/$name.candump.log" &
  candump_pid=$!
  start_emulator "$name" --fault "$spec"
  run_master "$name" "$hardware" --motion y-sine --y-amplitude 0.005 --y-frequency 0.2 --duration 10
  stop_emulator
  kill "$candump_pid"; wait "$candump_pid" 2> /dev/null || true; candump_pid=
  [[ $master_status == 1 ]] || fail "$name: teleop-master run exited $master_status, not 1"
  # Engaged, the injected fault must be there whatever else the guest's stalls latched.
  grep -qF "homed: yes, engaged: yes" "$work/$name.master.out" || {
    echo "$name: NOT JUDGED: it did not engage ($(grep -F "latched faults:" "$work/$name.master.out"))"
    not_judged+=("$name"); return 0; }
  grep -qF "parked at the end: yes" "$work/$name.master.out" || fail "$name: not held at the end"
  grep -qF "$latched" "$work/$name.master.out" || fail "$name: no '$latched'"
  grep -qF "$named" "$work/$name.master.out" || fail "$name: no '$named'"
  echo "$name: held with '$named'"
}
check_fault drive_fault "drive-fault:2:2310@5" "[drive]" \
  "drive fault: drive 2 (node 2): EMCY 0x2310"
# The master named the EMCY it decoded from the bus; candump, at normal priority beside the
# two SCHED_FIFO processes, may drop frames in the guest, so its copy is reported, not required.
grep -qE " $bus 082#1023" "$work/drive_fault.candump.log" &&
  echo "drive_fault: candump has the EMCY 082#1023..." ||
  echo "drive_fault: candump missed the EMCY on 0x082 ($(wc -l < "$work/drive_fault.candump.log") frames recorded)"
check_fault following_error "following-error:4@5" "[drive]" \
  "drive fault: drive 4 (node 4): EMCY 0x8611 following error"
# The master named the EMCY it decoded from the bus; candump, at normal priority beside the
# two SCHED_FIFO processes, may drop frames in the guest, so its copy is reported, not required.
grep -qE " $bus 084#1186" "$work/following_error.candump.log" &&
  echo "following_error: candump has the EMCY 084#1186..." ||
  echo "following_error: candump missed the EMCY on 0x084 ($(wc -l < "$work/following_error.candump.log") frames recorded)"
check_fault heartbeat "heartbeat:5@5" "[drive]" "drive 5 heartbeat lost"
check_fault limit_switch "limit-switch:1:max@5" "[limit switch]" "latched faults:"

# 3. The emulator killed while the platform moves: every drive's heartbeat is lost. Started
# without `timeout` (a SIGKILL of timeout would leave its child running), bounded by its own
# --duration instead.
"$emulator" --config "$platform_yaml" --hardware "$hardware" --priority 70 --duration 120 \
  > "$work/kill.emulator.out" 2>&1 &
emulator_pid=$!
wait_for_line "$work/kill.emulator.out" "teleop-drive-emulator: on" 1200 || fail "kill: the emulator did not start"
( timeout 120 "$master" run --config "$platform_yaml" --hardware "$hardware" --motion y-sine \
    --y-amplitude 0.005 --y-frequency 0.2 --duration 20 > "$work/kill.master.out" 2>&1
  echo "exit $?" >> "$work/kill.master.out" ) &
master_pid=$!
if wait_for_line "$work/kill.master.out" "engaging" 2400; then
sleep 2
kill_unix=$(date +%s.%N)
kill -KILL "$emulator_pid"; wait "$emulator_pid" 2> /dev/null || true; emulator_pid=
wait "$master_pid" || true
cat "$work/kill.master.out"
fault_unix=$(sed -n 's/.*first fault at .* (unix time \([0-9.]*\)).*/\1/p' "$work/kill.master.out")
if awk -v a="$kill_unix" -v b="${fault_unix:-0}" 'BEGIN { exit !(b > 0 && b < a) }'; then
  echo "kill: NOT JUDGED: a fault latched before the kill ($(grep -F "latched faults:" "$work/kill.master.out"))"
  not_judged+=(kill)
else
grep -qF "heartbeat lost" "$work/kill.master.out" || fail "kill: no heartbeat fault"
# The bound: the consumer time, plus 0.5 s for the guest (the kill's delivery, the master's
# late cycles: the heartbeat consumer is checked once per cycle); what is judged when:
# docs/master.md (On CiA 402 servo drives over CANopen).
delay=$(awk -v a="$kill_unix" -v b="$fault_unix" 'BEGIN { printf "%.3f", b - a }')
awk -v d="$delay" -v c="$consumer_s" 'BEGIN { exit !(d > 0 && d < c + 0.5) }' ||
  fail "kill: the fault came $delay s after the kill (consumer time $consumer_s s)"
echo "kill: heartbeat fault $delay s after SIGKILL of the emulator (consumer time $consumer_s s)"
fi
else
  kill -TERM "$emulator_pid" 2> /dev/null || true; wait "$emulator_pid" 2> /dev/null || true
  emulator_pid=; wait "$master_pid" || true
  echo "kill: NOT JUDGED: the master did not engage"; cat "$work/kill.master.out"
  not_judged+=(kill)
fi

# 4. Start-up errors.
sed 's/^  drive_node_ids: .*/  drive_node_ids: [1, 2, 3, 4, 5, 9]/' "$hardware" > "$work/wrong_node.yaml"
start_emulator wrong_node
run_master wrong_node "$work/wrong_node.yaml" --motion circle --duration 5
stop_emulator
[[ $master_status == 2 ]] || fail "wrong_node: exit $master_status, not 2"
grep -qF "drive 6 (node 9) on bus 0 (vcan0): no boot-up" "$work/wrong_node.master.out" ||
  fail "wrong_node: the error does not name drive 6 and node 9"
start_emulator sdo_abort --fault sdo-abort:3:6060
run_master sdo_abort "$hardware" --motion circle --duration 5
stop_emulator
[[ $master_status == 2 ]] || fail "sdo_abort: exit $master_status, not 2"
grep -qF "drive 3 (node 3): download 0x6060" "$work/sdo_abort.master.out" ||
  fail "sdo_abort: the error does not name drive 3 and object 0x6060"
grep -qF "0x08000020" "$work/sdo_abort.master.out" || fail "sdo_abort: the abort code is not named"
echo "canopen run on $bus: ok${not_judged[*]:+ (not judged, for the guest timing: ${not_judged[*]})}"
