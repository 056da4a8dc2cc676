#!/bin/bash
# The slave and the ECU emulator on vcan0 inside user-mode Linux (slave_vehicle_test.sh), then
# the DBC cross-check of the drive on the host: candump's recording decoded with the committed
# DBC by python3-can and python3-canmatrix against the slave's own CSV of decoded values.
# Python runs on the host because importing these packages through the guest's hostfs takes
# minutes.
#   slave_vehicle_crosscheck_test.sh TELEOP_SLAVE TELEOP_VEHICLE_SIM SCENARIO SLAVE_YAML VEHICLE_DBC
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/teleop-slave-crosscheck.XXXXXX")
trap 'rm -rf "$out"' EXIT
bash "$here/run-in-uml.sh" --timeout 300 -- bash "$here/slave_vehicle_test.sh" "$1" "$2" "$3" "$4" "$out"
status=$?
[[ $status == 0 ]] || exit "$status"   # 77 (no user-mode Linux) is passed on as a skip
/usr/bin/python3 "$here/slave_dbc_crosscheck.py" "$5" "$out/drive.candump.log" "$out/drive.csv"
