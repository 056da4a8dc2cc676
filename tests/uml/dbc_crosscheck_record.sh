#!/bin/bash
# Runs inside user-mode Linux (see dbc_crosscheck_test.sh): candump records vcan0 in its log
# format while can_dbc_crosscheck_sender sends every vehicle message through SocketCanPort.
#   dbc_crosscheck_record.sh SENDER OUT_DIR   -> OUT_DIR/candump.log, OUT_DIR/own.jsonl
set -euo pipefail
sender=$1
out=$2
bus=vcan0
trap 'kill "${candump_pid:-}" 2> /dev/null || true' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Waits (bounded) until candump's log has a line containing TEXT. candump writes each frame
# as it reads it, in order: seeing a frame means every earlier one is in the log.
in_log() {
  for _ in $(seq 1 400); do
    grep -qF -- "$1" "$out/candump.log" && return 0
    sleep 0.025
  done
  return 1
}

# candump -L: the log format of candump -l, written to standard output.
candump -L "$bus" > "$out/candump.log" &
candump_pid=$!
# It is recording once a start marker shows up; send it until then.
ready=0
for _ in $(seq 1 400); do
  cansend "$bus" 7FF#A5
  if grep -qF "7FF#A5" "$out/candump.log"; then ready=1; break; fi
  sleep 0.025
done
[[ $ready == 1 ]] || fail "candump never recorded the start marker"

"$sender" "$bus" "$out/own.jsonl"
cansend "$bus" 7FE#5A   # end marker: once it is in the log, so is everything before it
in_log "7FE#5A" || fail "candump did not record the end marker"
kill -INT "$candump_pid"
wait "$candump_pid" || true
echo "candump recorded $(wc -l < "$out/candump.log") frames, markers included"
