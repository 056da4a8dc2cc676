#!/bin/bash
# The emergency stop end to end, master, slave and an e-stop station as separate processes on
# loopback DDS. What the vehicle did is read from the slave's cycle log (--log) and summary
# (--summary); what the master made of it from its log, its last line, its exit status and
# master_summary.json.
#   estop_test.sh MODE TELEOP_MASTER TELEOP_SLAVE TELEOP_ESTOP SCENARIO_DIR
# MODE:
#   master      the scripted operator's emergency stop (estop_rearm.yaml) reaches the slave on
#               the topic (estop_remote) and in the driver controls (estop_command); released
#               and reset by the script, the vehicle waits in standby for the re-arm; the
#               master exits 0 (a stop it commanded).
#   station     teleop-estop engaged stops the driving vehicle; released, it stays stopped;
#               `teleop-master reset` and the script's re-arm drive again; the master exits 4
#               (a stop its operator did not command) and says so in its last line.
#   late_slave  a slave that starts while a station's stop is engaged never drives.
#   two_stations  station front engaged, then station rear released: a reset is refused while
#               front still holds its stop (one released station never clears another's);
#               once front releases too, the reset clears the stop.
#   stall       SIGSTOP of the slave for 2 s: the master says the vehicle state is missing,
#               then logs the loop_stall stop, and exits 4.
set -u
mode=$1 master=$2 slave=$3 estop=$4 scenarios=$5
source "$(dirname "$0")/lib.sh"
teleop_reserve_dds_domain domain || exit 1

socket=$work/master.sock

# The slave's time now (its CSV's last row).
slave_t() { tail -n 1 "$work/slave.csv" | cut -d, -f1; }
# wait_slave_t T SECONDS: until the slave's log reaches slave time T, bounded.
wait_slave_t() {
  local deadline=$((SECONDS + $2))
  while ((SECONDS < deadline)); do
    awk -v l="$(slave_t)" -v t="$1" 'BEGIN { exit !(l + 0 > t + 0) }' && return 0
    sleep 0.05
  done
  fail "the slave's log did not reach t=$1 s"
}
# rows CSV FROM TO: the CSV rows with FROM <= t_s < TO as "t mode cause speed".
rows() {
  local t m c v
  t=$(csv_column "$1" t_s); m=$(csv_column "$1" mode); c=$(csv_column "$1" stop_cause)
  v=$(csv_column "$1" speed_mps)
  awk -F, -v t="$t" -v m="$m" -v c="$c" -v v="$v" -v a="$2" -v b="$3" \
    'NR > 1 && $t + 0 >= a + 0 && $t + 0 < b + 0 { print $t, $m, $c, $v }' "$1"
}
# first_mode_t CSV MODE FROM: the slave time of the first row in MODE at or after FROM.
first_mode_t() { rows "$1" "$3" inf | awk -v m="$2" '$2 == m { print $1; exit }'; }
armed_time() {
  wait_for_text "$work/slave.log" "mode driving" 60 || fail "the slave never started driving"
  grep -m1 "mode driving" "$work/slave.log" | sed -E 's/^t=([0-9.]+) s.*/\1/'
}
# The slave at its default SCHED_FIFO priority where granted (a warning where not): at normal
# priority, on a host loaded by parallel builds, its loop stalled past the 100 ms link-loss
# time (a loop_stall stop) in a run of this test, and the stall test needs that to be its own.
start_slave() {
  start slave "$slave" --sim --dds --domain "$domain" --scenario "$1" --duration 90 \
    --log "$work/slave.csv" --summary "$work/slave_summary.json"
}
# master_end STATUS TEXT: the master ends by itself with STATUS and a last line with TEXT.
# On a host loaded beyond the slave's 100 ms bounds the vehicle may stop for link_loss or
# loop_stall on its own first (seen here with four builds running): then the master must say
# exactly that (exit 4 naming the cause, which the slave's own summary lists), and the run,
# which is not the scripted one, is skipped rather than judged.
master_end() {
  wait_exit "$master_pid" 90
  local last
  last=$(tail -n 1 "$work/master.log")
  echo "master: exit $exit_status, last line: $last"
  [[ $exit_status -eq $1 && $last == "drive: exit $1: "*"$2"* ]] && return 0
  if [[ $exit_status -eq 4 && $last =~ stopped\ for\ (link_loss|loop_stall) &&
        $2 != "${BASH_REMATCH[1]}" ]]; then
    local cause=${BASH_REMATCH[1]}
    stop_cleanly "$slave_pid" 10 teleop-slave
    jq -e --arg c "$cause" '[.stops[].cause] | index($c)' "$work/slave_summary.json" > /dev/null ||
      fail "the master reports a $cause stop that the slave's summary does not list"
    echo "SKIP: the host stalled the link or the slave (a $cause stop the script did not" \
      "cause; the master reported it correctly with exit 4)"
    exit 77
  fi
  fail "teleop-master drive exited with $exit_status and '$last', not $1 and '$2'"
}
# driving_again CSV AFTER: the vehicle drives (mode driving, over 0.3 m/s) after slave time AFTER.
driving_again() {
  rows "$1" "$2" inf | awk '$2 == "driving" && $4 > 0.3 { found = 1 } END { exit !found }'
}

case $mode in
  master)
    start_slave "$scenarios/estop_rearm.yaml"
    start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenarios/estop_rearm.yaml" \
      --duration 19 --control-socket "$socket" --out "$work/master"
    armed=$(armed_time)
    echo "armed at slave time $armed s"
    master_end 0 "as commanded"
    stop_cleanly "$slave_pid" 10 teleop-slave
    estop_t=$(first_mode_t "$work/slave.csv" emergency_stop "$armed")
    [[ -n $estop_t ]] || fail "the vehicle never entered emergency_stop"
    echo "emergency stop at slave time $estop_t s (script: armed + 4 s)"
    awk -v e="$estop_t" -v a="$armed" 'BEGIN { exit !(e - a > 3.5 && e - a < 5.5) }' ||
      fail "the emergency stop came at the wrong time"
    jq -e '.faults_latched_during_run | index("estop_remote") and index("estop_command")' \
      "$work/slave_summary.json" > /dev/null ||
      fail "the slave did not latch the topic's stop (estop_remote): $(jq -c .faults_latched_during_run "$work/slave_summary.json")"
    check_stop "$work/slave.csv" emergency_stop "$(awk -v a="$armed" 'BEGIN { print a + 13.5 }')" ||
      fail "the vehicle did not stop, or drove before the re-arm"
    standby_t=$(first_mode_t "$work/slave.csv" standby "$estop_t")
    echo "standby after the script's reset at slave time ${standby_t:-never} s (script: the stop + 3 s)"
    # From the stop, not from the arming: both are the script's events in slave time, while the
    # arming moves with the slave's start-up grace (a first sample inside it is refused).
    awk -v s="${standby_t:-0}" -v e="$estop_t" 'BEGIN { exit !(s - e > 2.9 && s - e < 4.5) }' ||
      fail "the script's release and reset did not bring the vehicle to standby"
    driving_again "$work/slave.csv" "$(awk -v a="$armed" 'BEGIN { print a + 13.9 }')" ||
      fail "the vehicle did not drive again after the re-arm"
    jq -e '[.vehicle_stops[] | select(.cause == "emergency_stop" and .owner == "operator")] | length == 1' \
      "$work/master/master_summary.json" > /dev/null ||
      fail "master_summary.json does not list the operator's stop: $(jq -c .vehicle_stops "$work/master/master_summary.json")"
    jq -e '.exit_status == 0 and .emergency_stop.engagements == 1' "$work/master/master_summary.json" \
      > /dev/null || fail "master_summary.json: $(jq -c '{exit_status, emergency_stop}' "$work/master/master_summary.json")"
    ;;

  station)
    mkfifo "$work/estop.in"
    exec 3<> "$work/estop.in"
    # Its stdin is the FIFO (a background command of `start` would get /dev/null).
    "$estop" --domain "$domain" --station bench --start-released < "$work/estop.in" \
      > "$work/estop.log" 2>&1 &
    estop_pid=$!
    started_pids+=("$estop_pid")
    wait_for_text "$work/estop.log" "released" 20 || fail "teleop-estop did not start"
    start_slave "$scenarios/drive_rearm.yaml"
    start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenarios/drive_rearm.yaml" \
      --duration 30 --control-socket "$socket" --out "$work/master"
    armed=$(armed_time)
    echo "armed at slave time $armed s"
    wait_slave_t "$(awk -v a="$armed" 'BEGIN { print a + 4 }')" 30
    engaged_at=$(now_s)
    echo engage >&3
    wait_for_text "$work/slave.log" "mode emergency_stop" 5 || fail "the station's stop did not stop the vehicle"
    awk -v a="$engaged_at" -v b="$(now_s)" 'BEGIN { d = b - a
      printf "station engage -> the slave in emergency_stop (its log): %.3f s\n", d; exit !(d <= 1.0) }' ||
      fail "the station's stop took longer than 1 s to reach the vehicle"
    wait_slave_t "$(awk -v a="$armed" 'BEGIN { print a + 6 }')" 30
    echo release >&3
    wait_for_text "$work/estop.log" "released (the vehicle stays stopped" 5 || fail "the station did not release"
    released=$(slave_t)
    wait_slave_t "$(awk -v r="$released" 'BEGIN { print r + 1 }')" 10
    rows "$work/slave.csv" "$released" inf | awk '$2 != "emergency_stop" { bad = 1 } END { exit bad }' ||
      fail "the vehicle left emergency_stop after the station's release, without a reset"
    "$master" estop status --control-socket "$socket" || fail "estop status failed"
    "$master" reset --control-socket "$socket" | tee "$work/reset.out"
    [[ ${PIPESTATUS[0]} -eq 0 ]] || fail "teleop-master reset failed"
    wait_for_text "$work/slave.log" "mode standby" 5 || fail "the reset did not clear the stop"
    reset_t=$(slave_t)
    echo "released at slave time $released s, reset at $reset_t s"
    awk -v r="$reset_t" -v a="$armed" 'BEGIN { exit !(r - a < 13.5) }' ||
      fail "the reset came after the script's re-arm: the test cannot tell the two apart"
    master_end 4 "emergency_stop"
    stop_cleanly "$slave_pid" 10 teleop-slave
    check_stop "$work/slave.csv" emergency_stop "$(awk -v a="$armed" 'BEGIN { print a + 13.5 }')" ||
      fail "the vehicle did not stop, or drove before the re-arm"
    driving_again "$work/slave.csv" "$(awk -v a="$armed" 'BEGIN { print a + 13.9 }')" ||
      fail "the vehicle did not drive again after the reset and the re-arm"
    jq -e '[.vehicle_stops[] | select(.cause == "emergency_stop" and .owner == "uncommanded")] | length >= 1' \
      "$work/master/master_summary.json" > /dev/null ||
      fail "master_summary.json does not list the station's stop: $(jq -c .vehicle_stops "$work/master/master_summary.json")"
    kill -TERM "$estop_pid"; wait_exit "$estop_pid" 10
    [[ $exit_status -eq 0 ]] || fail "teleop-estop exited with $exit_status on SIGTERM"
    ;;

  late_slave)
    start estop "$estop" --domain "$domain" --station bench < /dev/null
    wait_for_text "$work/estop.log" "ENGAGED" 20 || fail "teleop-estop did not start engaged"
    start_slave "$scenarios/drive_rearm.yaml"
    start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenarios/drive_rearm.yaml" \
      --duration 20 --control-socket "$socket" --out "$work/master"
    wait_for_text "$work/slave.log" "mode emergency_stop" 20 ||
      fail "the slave did not take the station's engaged stop"
    master_end 4 "emergency_stop"
    stop_cleanly "$slave_pid" 10 teleop-slave
    rows "$work/slave.csv" 0 inf | awk '$2 == "driving" || $4 > 0.05 { bad = 1 } END { exit bad }' ||
      fail "the vehicle moved while a station's stop was engaged"
    # The slave takes the station's word as soon as discovery delivers it (transient local):
    # at its first cycle, or within a second when the station's sample comes later.
    first=$(grep -m1 "mode emergency_stop" "$work/slave.log")
    echo "the slave entered emergency_stop: $first"
    awk -v t="$(echo "$first" | sed -E 's/^t=([0-9.]+) s.*/\1/')" 'BEGIN { exit !(t < 2) }' ||
      fail "the slave took more than 2 s to take the station's engaged stop"
    kill -TERM "$estop_pid"; wait_exit "$estop_pid" 10
    ;;

  two_stations)
    start front "$estop" --domain "$domain" --station front < /dev/null
    wait_for_text "$work/front.log" "ENGAGED" 20 || fail "station front did not start engaged"
    start_slave "$scenarios/drive_rearm.yaml"
    start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenarios/drive_rearm.yaml" \
      --duration 25 --control-socket "$socket" --out "$work/master"
    wait_for_text "$work/slave.log" "mode emergency_stop" 20 ||
      fail "the slave did not take station front's engaged stop"
    start rear "$estop" --domain "$domain" --station rear --start-released < /dev/null
    wait_for_text "$work/rear.log" "released" 20 || fail "station rear did not start"
    sleep 1  # rear's released sample reaches the slave (discovery, then transient local)
    "$master" reset --control-socket "$socket" > "$work/reset1.out" 2>&1
    asked=$(slave_t)
    wait_slave_t "$(awk -v a="$asked" 'BEGIN { print a + 1.5 }')" 15
    rows "$work/slave.csv" "$asked" inf | awk '$2 != "emergency_stop" { bad = 1 } END { exit bad }' ||
      fail "a reset cleared the stop while station front still held it (station rear had released)"
    echo "reset with front engaged and rear released: the vehicle stayed in emergency_stop"
    kill -TERM "$front_pid"; wait_exit "$front_pid" 10
    # SIGTERM leaves front's last word (engaged) behind; a released front is a new station
    # process under the same name.
    start front2 "$estop" --domain "$domain" --station front --start-released < /dev/null
    wait_for_text "$work/front2.log" "released" 20 || fail "station front did not restart released"
    sleep 1
    "$master" reset --control-socket "$socket" | tee "$work/reset2.out"
    wait_for_text "$work/slave.log" "mode standby" 5 ||
      fail "with every station released the reset did not clear the stop"
    stop_cleanly "$slave_pid" 10 teleop-slave
    ;;

  stall)
    start_slave "$scenarios/drive_rearm.yaml"
    start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenarios/drive_rearm.yaml" \
      --duration 25 --park-after-vehicle-loss 10 --control-socket "$socket" --out "$work/master"
    armed=$(armed_time)
    wait_slave_t "$(awk -v a="$armed" 'BEGIN { print a + 4 }')" 30
    stopped_at=$(now_s)
    kill -STOP "$slave_pid"
    wait_for_text "$work/master.log" "vehicle state missing" 5 ||
      { kill -CONT "$slave_pid"; fail "the master did not notice the silent vehicle"; }
    noticed_at=$(now_s)
    sleep 2  # the stall itself: the slave stays stopped for 2 s
    kill -CONT "$slave_pid"
    awk -v a="$stopped_at" -v b="$noticed_at" 'BEGIN { d = b - a
      printf "SIGSTOP -> the master says the vehicle state is missing: %.3f s (bound: --stale-after 0.1 s + 1 s)\n", d
      exit !(d <= 1.1) }' || fail "the master took too long to notice"
    wait_for_text "$work/master.log" "stop cause loop_stall" 10 ||
      fail "the master did not log the vehicle's loop_stall stop"
    wait_for_text "$work/master.log" "vehicle state back" 10 || fail "the master did not see the state back"
    grep -E "vehicle state missing|vehicle state back|loop_stall" "$work/master.log"
    master_end 4 "loop_stall"
    stop_cleanly "$slave_pid" 10 teleop-slave
    check_stop "$work/slave.csv" loop_stall "$(awk -v a="$armed" 'BEGIN { print a + 13.5 }')" ||
      fail "the vehicle did not stop after the stall, or drove before the re-arm"
    jq -e '.vehicle_state_gaps | length >= 1' "$work/master/master_summary.json" > /dev/null ||
      fail "master_summary.json lists no vehicle-state gap"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "PASS"
