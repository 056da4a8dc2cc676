#!/bin/bash
# Runs inside user-mode Linux (see CMakeLists.txt): deploy/can/can-up.sh against the real
# kernel and the real ip: creates and brings up vcan1 (--vcan), is idempotent, takes it down,
# fails with its statuses for a missing interface (3) and for non-CAN or wrong-kind ones (4);
# then teleop-slave runs as a real vehicle does (--can vcan1 --dds, no scenario) until SIGTERM,
# sending its actuator commands on the bus. The fake-ip test (tests/deploy) checks the
# bitrate path, which needs a real controller.
#   can_up_test.sh CAN_UP_SH TELEOP_SLAVE DOMAIN
set -uo pipefail
can_up=$1
slave=$2
domain=$3
work=$(mktemp -d)
trap 'kill "${slave_pid:-}" 2> /dev/null || true; rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# expect STATUS TEXT ARGS...: can-up.sh ARGS exits STATUS with TEXT in its output.
expect() {
  local want=$1 text=$2
  shift 2
  bash "$can_up" "$@" > "$work/out" 2>&1
  local status=$?
  cat "$work/out"
  [[ $status == "$want" ]] || fail "can-up.sh $*: exit status $status, expected $want"
  grep -qF -- "$text" "$work/out" || fail "can-up.sh $*: no \"$text\" in its output"
  echo "ok: can-up.sh $* -> $status"
}
flags() { ip link show dev "$1" | head -n 1 | sed -E 's/^[0-9]+: [^:]+: <([^>]*)>.*/\1/'; }

ip link show dev vcan1 > /dev/null 2>&1 && fail "vcan1 exists before the test"
expect 0 "vcan1 is up" --vcan vcan1
[[ ,$(flags vcan1), == *,UP,* ]] || fail "vcan1 is not up: $(flags vcan1)"
expect 0 "vcan1 is already up" --vcan vcan1
expect 0 "vcan1 is down" --down vcan1
[[ ,$(flags vcan1), != *,UP,* ]] || fail "vcan1 is still up: $(flags vcan1)"
expect 0 "vcan1 is up" --vcan vcan1
expect 3 "no network interface 'can0'" can0
expect 4 "'lo' is not a CAN interface (link type loopback)" lo
expect 4 "'vcan1' is a virtual CAN interface (vcan)" vcan1

# The slave as a service runs it: no scenario, no duration, stopped by SIGTERM.
"$slave" --can vcan1 --dds --domain "$domain" --priority 0 > "$work/slave.log" 2>&1 &
slave_pid=$!
wait_for_line "$work/slave.log" "CAN interface vcan1, no scenario, until SIGINT/SIGTERM" 1200 ||
  { cat "$work/slave.log"; fail "the slave did not start on vcan1"; }
# Its commands (SteeringCommand 0x101, BrakeCommand 0x102, DriveCommand 0x103) on the bus.
timeout 30 candump -n 30 vcan1 > "$work/candump.log" || fail "candump saw no frames on vcan1"
for id in 101 102 103; do
  grep -qE "vcan1 +$id +\[" "$work/candump.log" ||
    { cat "$work/candump.log"; fail "no frame $id from the slave on vcan1"; }
done
echo "ok: the slave sends 0x101, 0x102, 0x103 on vcan1"
kill -TERM "$slave_pid"
wait "$slave_pid"
status=$?
slave_pid=
grep -v '^t=' "$work/slave.log" | head -n 20
[[ $status == 0 ]] || fail "the slave exited $status after SIGTERM"
grep -qF "stopped by a signal" "$work/slave.log" || fail "the slave did not report the signal"
echo "ok: teleop-slave --can vcan1 --dds without a scenario ran until SIGTERM and exited 0"
