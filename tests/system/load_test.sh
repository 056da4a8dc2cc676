#!/bin/bash
# The demo drive on a loaded host, as a vehicle computer might be: two CPU hogs keep both
# cores busy at the processes' own nice level for the whole drive, and six teleop-spy
# processes echo every topic of the contract. The vehicle stops only where the scenario makes
# it stop (the obstacle, the emergency stop): no link-loss or loop-stall stop, no latched
# fault; the master's platform ends parked without a fault. The loops run at their shipped
# SCHED_FIFO priorities where this host grants them (as the systemd units do), as the demo.
#   load_test.sh TELEOP_MASTER TELEOP_SLAVE SCENARIO     (TELEOP_SPY: the spy binary)
# Prints the stops, the loops' overruns and the cue age; bounded: the hogs end with the drive.
set -u
master=$1 slave=$2 scenario=$3
spy=${TELEOP_SPY:?TELEOP_SPY names teleop-spy}
source "$(dirname "$0")/lib.sh"
teleop_reserve_dds_domain domain || exit 1
command -v jq > /dev/null || fail "jq is not installed (deploy/install-deps.sh)"

scenario_s=$(awk '/^duration_s:/ {print $2; exit}' "$scenario")
[[ -n $scenario_s ]] || fail "$scenario has no duration_s"
master_s=$(awk -v s="$scenario_s" 'BEGIN {print s + 5}')
slave_s=$(awk -v s="$master_s" 'BEGIN {print s + 5}')
hog_s=$(awk -v s="$slave_s" 'BEGIN {print s + 5}')

# Each hog ends by itself after hog_s, and is itself the process that the cleanup kills
# (a wrapper such as timeout would leave its child spinning when killed).
for hog in 1 2; do
  start "hog$hog" bash -c "end=\$((SECONDS + ${hog_s%.*})); while ((SECONDS < end)); do :; done"
done
for topic in driver_controls emergency_stop vehicle_state ranges platform_state health; do
  start "spy_$topic" "$spy" --domain "$domain" echo "$topic" --json --duration "$slave_s"
done

start slave "$slave" --sim --dds --domain "$domain" --scenario "$scenario" \
  --duration "$slave_s" --log "$work/slave.csv" --summary "$work/slave_summary.json"
start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenario" \
  --duration "$master_s" --out "$work/master"
wait_exit "$master_pid" $((${master_s%.*} + 60))
master_status=$exit_status
wait_exit "$slave_pid" 60
[[ $exit_status -eq 0 ]] || fail "teleop-slave exited with $exit_status"
[[ -f $work/slave_summary.json && -f $work/master/master_summary.json ]] ||
  fail "a summary is missing"

jq -r '"vehicle stops: " + ([.stops[] | "\(.cause) at \(.t_s | . * 100 | round / 100) s"] | join(", "))' \
  "$work/slave_summary.json"
jq -r '"master: exit \(.exit_status) (\(.exit_reason)); loop \(.loop.cycles) cycles, \(.loop.overruns) overruns, cycle max \(.loop.cycle_max_us | round) us; cue age p50 \(.cue_age_ms.p50 | . * 100 | round / 100) / p99 \(.cue_age_ms.p99 | . * 100 | round / 100) ms; faults: \(.latched_faults | join(",") | if . == "" then "none" else . end)"' \
  "$work/master/master_summary.json"
for topic in vehicle_state platform_state; do
  echo "spy echoed $(grep -c '^{' "$work/spy_$topic.log") $topic samples"
done

unexpected=$(jq -r '[.stops[] | select(.cause != "obstacle" and .cause != "emergency_stop") | .cause] | join(",")' \
  "$work/slave_summary.json")
[[ -z $unexpected ]] || fail "the vehicle stopped for $unexpected under load"
# The scenario's emergency stop latches the e-stop's own faults; any other is the load's.
others=$(jq -r '[.faults_latched_during_run[] | select(startswith("estop_") | not)] | join(",")' \
  "$work/slave_summary.json")
[[ -z $others ]] || fail "the slave latched $others under load"
[[ $(jq '.latched_faults | length' "$work/master/master_summary.json") -eq 0 ]] ||
  fail "the master latched $(jq -c .latched_faults "$work/master/master_summary.json")"
[[ $(jq -r '.parked_at_end' "$work/master/master_summary.json") == true ]] ||
  fail "the platform did not end parked"
# The scenario's own stops are the operator's (the e-stop) and the obstacle's, which the
# master reports as a stop it did not command: exit 4 is the expected verdict, 0 as well.
[[ $master_status -eq 0 || $master_status -eq 4 ]] ||
  fail "teleop-master drive exited with $master_status: $(tail -n 1 "$work/master.log")"
grep -q "^{" "$work/spy_vehicle_state.log" || fail "the spy saw no vehicle state"
echo "PASS"
