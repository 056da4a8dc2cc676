#!/bin/bash
# The DBC cross-check: records the bus inside user-mode Linux (dbc_crosscheck_record.sh), then
# decodes the recording on the host with the committed DBC (dbc_crosscheck.py, through
# python3-can and python3-canmatrix) and compares with the sender's own log. Python runs on the
# host because importing these packages through the guest's hostfs takes minutes.
#   dbc_crosscheck_test.sh SENDER VEHICLE_DBC
set -u
sender=$1
dbc=$2
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
out=$(mktemp -d "${TMPDIR:-/tmp}/teleop-dbc-crosscheck.XXXXXX")
trap 'rm -rf "$out"' EXIT
bash "$here/run-in-uml.sh" -- bash "$here/dbc_crosscheck_record.sh" "$sender" "$out"
status=$?
[[ $status == 0 ]] || exit "$status"   # 77 (no user-mode Linux) is passed on as a skip
/usr/bin/python3 "$here/dbc_crosscheck.py" "$dbc" "$out/candump.log" "$out/own.jsonl"
