#!/bin/bash
# The harness itself: the guest has vcan0 and vcan1, the command runs in the given folder with
# this environment, and a failing status comes back to the host.
#   harness_selftest.sh PATH/TO/run-in-uml.sh
set -u
harness=$1
export TELEOP_UML_SELFTEST_VALUE="a b'c"
output=$(bash "$harness" --vcan 2 --workdir /usr -- bash -c \
  'test -d /sys/class/net/vcan0 && test -d /sys/class/net/vcan1 && test "$PWD" = /usr &&
   test "$TELEOP_UML_SELFTEST_VALUE" = "a b'"'"'c" && echo guest-ok && exit 3')
status=$?
echo "$output"
if [[ $status == 77 ]]; then exit 77; fi
[[ $status == 3 ]] || { echo "FAIL: expected the guest's status 3, got $status"; exit 1; }
grep -q guest-ok <<< "$output" || { echo "FAIL: the guest's output did not come back"; exit 1; }
echo "harness self-test: ok"
