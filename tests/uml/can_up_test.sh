#!/bin/bash
# Runs inside user-mode Linux (see CMakeLists.txt): deploy/can/can-up.sh against the real
# kernel and the real ip: creates and brings up vcan1 (--vcan), is idempotent, takes it down,
# fails with its statuses for a missing interface (3) and for non-CAN or wrong-kind ones (4);
# then teleop-slave runs as a real vehicle does (--can vcan1 --dds, no scenario) until SIGTERM,
# sending its actuator commands on the bus; and, as an unprivileged user with the real-time
# limits of its systemd unit, gets SCHED_FIFO and mlockall (without them: the warning). The
# fake-ip test (tests/deploy) checks the bitrate path, which needs a real controller.
#   can_up_test.sh CAN_UP_SH TELEOP_SLAVE DOMAIN SLAVE_UNIT_TEMPLATE
set -uo pipefail
can_up=$1
slave=$2
domain=$3
unit=$4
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

# The unit's limits (LimitRTPRIO, LimitMEMLOCK) for the user nobody: the loop gets both; with
# no real-time limits it runs, warning that it did not.
rtprio=$(sed -n 's/^LimitRTPRIO=//p' "$unit")
memlock=$(sed -n 's/^LimitMEMLOCK=//p' "$unit")
[[ $rtprio =~ ^[0-9]+$ && $memlock == infinity ]] || fail "$unit: LimitRTPRIO '$rtprio', LimitMEMLOCK '$memlock'"
# nobody may not be able to reach the checkout (a clone inside a 0700 folder, as mktemp -d
# makes it): the binary and the files it reads go to a folder it can read, named explicitly.
deploy=$(cd "$(dirname "$can_up")/.." && pwd)
public=$work/public
mkdir -p "$public" && chmod 755 "$work" "$public"
cp "$slave" "$deploy/config/slave.yaml" "$deploy/dds/teleop_profiles.xml" "$public/" &&
  chmod -R a+rX "$public" || fail "cannot copy the slave for nobody"
run_as_nobody() {
  prlimit "$@" setpriv --reuid=65534 --regid=65534 --clear-groups \
    "$public/$(basename "$slave")" --config "$public/slave.yaml" \
    --profiles-file "$public/teleop_profiles.xml" --can vcan1 --dds --domain "$domain" \
    --duration 1 > "$work/nobody.log" 2>&1 ||
    { cat "$work/nobody.log"; fail "the slave as nobody exited non-zero"; }
}
run_as_nobody --rtprio="$rtprio" --memlock=unlimited
if grep -F "warning" "$work/nobody.log"; then
  fail "as nobody with LimitRTPRIO=$rtprio and LimitMEMLOCK=infinity the slave did not get SCHED_FIFO and mlockall"
fi
echo "ok: as nobody with the unit's limits: SCHED_FIFO and mlockall granted"
run_as_nobody --rtprio=0 --memlock=65536
grep -F "warning" "$work/nobody.log" | grep -qF "SCHED_FIFO not granted" ||
  { cat "$work/nobody.log"; fail "as nobody without limits the slave did not warn"; }
echo "ok: as nobody without them: $(grep -F warning "$work/nobody.log")"
