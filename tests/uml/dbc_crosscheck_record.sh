#!/bin/bash
# Runs inside user-mode Linux (see dbc_crosscheck_test.sh): candump records vcan0 in its log
# format while can_dbc_crosscheck_sender sends every vehicle message through SocketCanPort.
#   dbc_crosscheck_record.sh SENDER OUT_DIR   -> OUT_DIR/candump.log, OUT_DIR/own.jsonl
set -euo pipefail
sender=$1
out=$2
bus=vcan0
trap 'kill "${candump_pid:-}" 2> /dev/null || true' EXIT
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# candump -L: the log format of candump -l, written to standard output; recording once it
# has logged the start marker. candump writes each frame as it reads it, in order: seeing a
# frame means every earlier one is in the log.
start_candump "$bus" "$out/candump.log"

"$sender" "$bus" "$out/own.jsonl"
cansend "$bus" 7FE#5A   # end marker: once it is in the log, so is everything before it
wait_for_line "$out/candump.log" "7FE#5A" || fail "candump did not record the end marker"
kill -INT "$candump_pid"
wait "$candump_pid" || true
echo "candump recorded $(wc -l < "$out/candump.log") frames, markers included"
