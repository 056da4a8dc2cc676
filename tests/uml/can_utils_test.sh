#!/bin/bash
# Runs inside user-mode Linux (see CMakeLists.txt): SocketCanPort and can-utils on one vcan0.
# cansend -> our port (data frames, an extended frame, an injected bus-off error frame);
# our port -> candump's log; cansend's good, replayed and corrupt frames -> the E2E check.
#   can_utils_test.sh PATH/TO/can_port_probe
set -euo pipefail
probe=$1
bus=vcan0
work=$(mktemp -d)
trap 'kill "${candump_pid:-}" 2> /dev/null || true; rm -rf "$work"' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# candump in the background, recording.
start_candump "$bus" "$work/candump.log"

# Our port receives what cansend sends. The coprocess prints "ready" once its socket is bound.
coproc PROBE { "$probe" receive "$bus" 3 10000; }
# Bash forgets PROBE once the coprocess exits: keep its output and pid.
exec {probe_out}<&"${PROBE[0]}"
probe_pid=$PROBE_PID
read -r -t 30 line <&"$probe_out" || fail "the probe did not start"
[[ $line == ready ]] || fail "probe said '$line'"
cansend "$bus" 123#DEADBEEF
cansend "$bus" 12345678#0102
cansend "$bus" 20000040#0000000000000000   # error frame: CAN_ERR_BUSOFF
expected=("123#DEADBEEF" "12345678#0102" "status bus-off")
for want in "${expected[@]}"; do
  read -r -t 30 line <&"$probe_out" || fail "the probe gave no line for '$want'"
  [[ $line == "$want" ]] || fail "probe received '$line', expected '$want'"
  echo "cansend -> SocketCanPort: $line"
done
wait "$probe_pid" || fail "the probe exited non-zero"

# candump sees what our port sends.
"$probe" send "$bus" 456#0102AB 1ABCDEF0#FF 000#
wait_for_line "$work/candump.log" "$bus 456#0102AB" || fail "candump did not log 456#0102AB"
wait_for_line "$work/candump.log" "$bus 1ABCDEF0#FF" || fail "candump did not log 1ABCDEF0#FF"
wait_for_line "$work/candump.log" "$bus 000#" || fail "candump did not log 000#"
echo "SocketCanPort -> candump: 456#0102AB 1ABCDEF0#FF 000#"
# The error frame never reaches a plain candump (no error mask), data frames from cansend do.
grep -qF "$bus 123#DEADBEEF" "$work/candump.log" || fail "candump missed cansend's frame"

# Frames injected with cansend reach the E2E check through the kernel: a good steering command
# (counter 5, its CRC in epoch 0, the probe's), the same frame replayed at once, the next one
# (counter 6), a corrupted CRC, an older frame of the epoch replayed later, and a truncated
# frame.
coproc CHECK { "$probe" steering "$bus" 6 10000; }
exec {check_out}<&"${CHECK[0]}"
check_pid=$CHECK_PID
read -r -t 30 line <&"$check_out" || fail "the steering probe did not start"
[[ $line == ready ]] || fail "steering probe said '$line'"
for frame in 101#1415D20496 101#1415D20496 101#AE16D20496 101#0016D20496 101#1415D20496 \
             101#1415D204; do
  cansend "$bus" "$frame"
done
expected=("101#1415D20496 e2e=initial error=none"
          "101#1415D20496 e2e=repeated error=none"
          "101#AE16D20496 e2e=ok error=none"
          "101#0016D20496 e2e=error error=wrong CRC"
          "101#1415D20496 e2e=stale error=none"
          "101#1415D204 e2e=error error=wrong dlc")
for want in "${expected[@]}"; do
  read -r -t 30 line <&"$check_out" || fail "the steering probe gave no line for '$want'"
  [[ $line == "$want" ]] || fail "steering probe said '$line', expected '$want'"
  echo "cansend -> E2E check: $line"
done
wait "$check_pid" || fail "the steering probe exited non-zero"
echo "can-utils interop: ok"
