#!/bin/bash
# Master and slave as separate processes on loopback DDS: SIGKILL of the slave makes the
# master wash its cue out (no vehicle state is fresh any more) and park the platform, ending
# its drive as "vehicle lost" (exit status 3).
#   kill_slave_test.sh TELEOP_MASTER TELEOP_SLAVE SCENARIO
set -u
master=$1 slave=$2 scenario=$3
source "$(dirname "$0")/lib.sh"
teleop_reserve_dds_domain domain || exit 1

start slave "$slave" --sim --dds --domain "$domain" --scenario "$scenario" --duration 60 \
  --priority 0
start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenario" --duration 60 \
  --out "$work/master"
wait_for_text "$work/slave.log" "mode driving" 40 || fail "the slave never started driving"
sleep 3
kill -9 "$slave_pid"; wait "$slave_pid" 2> /dev/null
killed_at=$(now_s)
wait_exit "$master_pid" 30
ended_at=$(now_s)
awk -v a="$killed_at" -v b="$ended_at" 'BEGIN {
  printf "SIGKILL of the slave -> master parked and ended: %.2f s\n", b - a }'
[[ $exit_status -eq 3 ]] || fail "teleop-master drive exited with $exit_status, not 3 (vehicle lost)"
grep -qi "vehicle lost" "$work/master.log" || fail "the master did not say the vehicle was lost"
grep -q "parked at the end: yes" "$work/master.log" || fail "the master did not end parked"
grep -q '"end_reason": *"vehicle_lost"' "$work/master/master_summary.json" ||
  fail "master_summary.json does not give vehicle_lost: $(cat "$work/master/master_summary.json")"
# The cue washed out before the park: the cue was used while the vehicle lived, then no longer.
fresh_col=$(csv_column "$work/master/platform.csv" cue_fresh)
[[ -n $fresh_col ]] || fail "platform.csv has no cue_fresh column"
awk -F, -v f="$fresh_col" 'NR > 1 { if ($f == 1) used = 1; last = $f }
  END { exit !(used && last == 0) }' "$work/master/platform.csv" ||
  fail "the cue was never used, or still used at the end"
echo "PASS"
