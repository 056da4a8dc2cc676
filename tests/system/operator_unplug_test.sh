#!/bin/bash
# The operator at a wheel (evdev; a FIFO stands in for the device node, the mapping gives the
# raw ranges, as tests/master/operator_input_test.cpp does): master and slave as processes on
# loopback. The operator arms and drives the vehicle with dead-man, gear button, brake and
# throttle; then the wheel is unplugged while the vehicle moves: the master publishes the safe
# stop at once and the vehicle stops (dead-man released); plugged back in, nothing moves
# until the operator presses the dead-man again.
#   operator_unplug_test.sh TELEOP_MASTER TELEOP_SLAVE SCENARIO
set -u
master=$1 slave=$2 scenario=$3
source "$(dirname "$0")/lib.sh"
teleop_reserve_dds_domain domain || exit 1

wheel=$work/event-wheel
mkfifo "$wheel" || fail "mkfifo"
plug() { exec 3<> "$wheel"; }  # read-write: never blocks, and the reader sees no end of file
unplug() { exec 3>&-; }        # the last writer gone: end of file, as ENODEV for a real node
# event TYPE CODE VALUE: one struct input_event (x86-64: 16 bytes of time, u16, u16, s32).
event() { perl -e 'print pack("x16 S< S< l<", @ARGV)' "$@" >&3; }
syn() { event 0 0 0; }
EV_KEY=1 EV_ABS=3
cat > "$work/operator.yaml" <<YAML
devices:
  device_1: {path: "$wheel"}
axes:
  steering: {device: 1, code: 0, raw_min: -1000, raw_max: 1000, dead_zone_fraction: 0, inverted: false}
  throttle: {device: 1, code: 2, raw_min: 0, raw_max: 1000, dead_zone_fraction: 0, inverted: false}
  brake: {device: 1, code: 5, raw_min: 0, raw_max: 1000, dead_zone_fraction: 0, inverted: false}
max_road_wheel_angle_deg: 30
buttons:
  enable: {device: 1, code: 288}
  emergency_stop: {device: 1, code: 289}
  emergency_stop_clear: {device: 1, code: 290}
  gear_drive: {device: 1, code: 291}
  gear_park: {device: 1, code: 292}
reopen_interval_s: 0.5
YAML

start slave "$slave" --sim --dds --domain "$domain" --scenario "$scenario" --duration 60 \
  --priority 0 --log "$work/slave.csv"
start master "$master" drive --engage --domain "$domain" --operator-input "$work/operator.yaml" \
  --duration 60
plug  # after the starts: a child holding the writer end would never let the reader see it go
wait_for_text "$work/master.log" "drive: engaged" 40 || fail "the platform did not engage"
# Dead-man held, drive selected, foot on the brake: the slave's safe first command.
event $EV_KEY 288 1; event $EV_KEY 291 1; event $EV_ABS 5 400; syn
event $EV_KEY 291 0; syn
wait_for_text "$work/slave.log" "mode driving" 10 || fail "the operator's wheel did not arm the vehicle"
event $EV_ABS 5 0; event $EV_ABS 2 300; syn  # off the brake, a third of the throttle
sleep 3
speed_col=$(csv_column "$work/slave.csv" speed_mps)
moving=$(tail -n 1 "$work/slave.csv" | cut -d, -f"$speed_col")
echo "driving from the wheel: $moving m/s"
awk -v v="$moving" 'BEGIN { exit !(v > 0.3) }' || fail "the wheel's throttle did not move the vehicle"

unplugged_at=$(now_s)
unplug
wait_for_text "$work/slave.log" "stop cause dead_man_released" 5 ||
  fail "the vehicle did not stop when the wheel went away"
awk -v a="$unplugged_at" -v b="$(now_s)" 'BEGIN {
  printf "unplug -> the slave stopping (dead-man released): %.3f s\n", b - a }'
wait_for_text "$work/master.log" "operator input lost (device lost)" 5 ||
  fail "the master did not report the lost wheel"

plug  # back in, the throttle still where it was in the last frame: no fresh dead-man press
wait_for_text "$work/master.log" "operator input valid" 10 || fail "the master did not reopen the wheel"
event $EV_ABS 2 300; syn
sleep 2
stop_cleanly "$master_pid" 40 "teleop-master drive"
stop_cleanly "$slave_pid" 10 teleop-slave

# From the stop on: a standstill within the controlled stop's time and no driving again (no
# fresh dead-man press came).
check_stop "$work/slave.csv" dead_man_released || fail "the vehicle did not stop safely, or drove again"
echo "PASS"
