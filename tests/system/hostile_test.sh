#!/bin/bash
# The vehicle obeys only its operator: teleop-slave (its simulated vehicle) and, in most cases,
# teleop-master drive (the scripted operator) as separate processes on loopback DDS, with a
# participant that no one authorised (tests/system/hostile_writer.cpp) writing on the same
# domain. Each case asserts what the vehicle did: its speed, mode and stop cause from the
# slave's cycle log and summary.
#   hostile_test.sh CASE TELEOP_MASTER TELEOP_SLAVE SCENARIO   (TELEOP_HOSTILE: the tool)
# (A station's stop, and a slave that starts under one, are tests/system/estop_test.sh's, with
# the real teleop-estop.) Cases:
#   alone         a stranger arms and drives the slave before the master: the first safe
#                 first command wins; the master is ignored until the stranger is lost and
#                 the vehicle stopped, and then takes over with its own safe first command
#   takeover      a stranger writes full throttle at 1 kHz with higher sequence numbers while
#                 the master drives: ignored and counted; the vehicle follows the master
#   max_sequence  one sample with sequence number 2^64-1: the master is not locked out
#   estop_nan | estop_stale | estop_foreign
#                 an emergency-stop flag in an invalid / stale / foreign sample stops the car
#   bad_values    every bad value the checks know, from the commander itself: each counted
#                 by its reason in the slave's summary, and none moves the vehicle
#   sigstop_slave | sigstop_master
#                 2 s of SIGSTOP: the vehicle stops (loop stall / link loss) and does not
#                 drive on after SIGCONT without a re-arm
#   clock_ahead | clock_behind
#                 the master's CLOCK_REALTIME 2 s ahead / behind the slave's (faketime):
#                 commands are judged by the slave's own clock and the vehicle drives
set -u
case_name=$1 master=$2 slave=$3 scenario=$4
hostile=${TELEOP_HOSTILE:?TELEOP_HOSTILE names the hostile writer}
source "$(dirname "$0")/lib.sh"
teleop_reserve_dds_domain domain || exit 1

# The slave's loop at its default SCHED_FIFO priority, as its unit runs it: a stall of the
# loop stops the vehicle, and a loaded test host must not starve it into one.
slave_args=(--sim --dds --domain "$domain" --scenario "$scenario"
            --log "$work/slave.csv" --summary "$work/summary.json")
master_args=(drive --engage --domain "$domain" --driver-scenario "$scenario")

start_slave() { start slave "$slave" "${slave_args[@]}" --duration "$1"; }
start_master() { start master "$master" "${master_args[@]}" --duration "$1"; }
hostile() { "$hostile" "$1" --domain "$domain" "${@:2}" >> "$work/hostile.log" 2>&1; }

# column NAME: the 1-based index of NAME in the slave's CSV.
column() { csv_column "$work/slave.csv" "$1"; }
# last_value NAME: NAME's value in the newest CSV row.
last_value() { tail -n 1 "$work/slave.csv" | cut -d, -f"$(column "$1")"; }
# slave_time: the newest CSV row's time (s since the slave's first cycle).
slave_time() { last_value t_s; }
# summary FILTER: a jq filter over the slave's summary.
summary() { jq -r "$1" "$work/summary.json"; }
# never_after T MODE: no row at t >= T has MODE (fails, naming the first such row's time).
never_after() {
  awk -F, -v tc="$(column t_s)" -v mc="$(column mode)" -v t0="$1" -v m="$2" '
    NR > 1 && $tc + 0 >= t0 + 0 && $mc == m { printf "%s at t=%s s\n", m, $tc; found = 1; exit }
    END { exit found }' "$work/slave.csv"
}
wait_driving() {
  wait_for_text "$work/slave.log" "mode driving" "${1:-40}" || fail "the vehicle never drove"
}
end_run() {
  stop_cleanly "$slave_pid" 15 teleop-slave
  [[ -s $work/summary.json ]] || fail "no summary"
  echo "summary: $(summary '{stops, rejected_commands, commander, foreign_writers, final_mode}' | tr -d '\n ')"
}

case $case_name in
  alone)
    start_slave 40
    sleep 1
    hostile drive --seconds 5 --throttle 0.3 &
    hostile_pid=$!
    wait_for_text "$work/slave.log" "commander is writer" 20 || fail "the stranger's command was not taken"
    wait_driving 20
    first=$(grep -m1 -o "commander is writer [0-9a-f.]*" "$work/slave.log" | awk '{print $4}')
    start_master 35
    wait "$hostile_pid"
    # The stranger is gone: a link-loss stop; the master's open throttle does not arm.
    wait_for_text "$work/slave.log" "stop cause link_loss" 10 || fail "no stop after the stranger left"
    lost_t=$(slave_time)
    wait_for_text "$work/slave.log" "ignoring driver controls from writer" 20 ||
      fail "the master's commands were not reported as ignored while the stranger commanded"
    # The master's scripted operator re-arms at 14 s of its drive: it takes over then.
    deadline=$((SECONDS + 40))
    while (($(grep -c "commander is writer" "$work/slave.log") < 2)); do
      ((SECONDS < deadline)) || fail "the master never took over"
      sleep 0.2
    done
    second=$(grep "commander is writer" "$work/slave.log" | sed -n 2p | awk '{print $NF}')
    [[ $first != "$second" ]] || fail "the same writer commanded twice"
    wait_for_text "$work/slave.log" "commander lost" 1 || fail "no log line for the lost commander"
    sleep 2
    mode=$(last_value mode)
    [[ $mode == driving ]] || fail "after the handover the vehicle is $mode, not driving"
    end_run
    echo "stranger $first drove, lost at t=$lost_t s; master $second took over"
    ;;
  takeover)
    start_slave 40
    start_master 40
    wait_driving
    sleep 2
    before=$(slave_time)
    hostile takeover --seconds 3
    sleep 1
    after=$(slave_time)
    # Through the attack: no stop, the accelerator and the steering are the master's.
    never_after "$before" stopping && never_after "$before" emergency_stop ||
      fail "the vehicle stopped during the takeover attempt"
    awk -F, -v tc="$(column t_s)" -v a="$(column DriveCommand.accelerator)" \
      -v s="$(column steering_setpoint_rad)" -v t0="$before" -v t1="$after" '
      NR > 1 && $tc + 0 >= t0 && $tc + 0 <= t1 {
        if ($a > max_a) max_a = $a; if ($s < min_s) min_s = $s }
      END { printf "during the attempt: accelerator <= %.3f, steering >= %.4f rad\n", max_a, min_s
            exit !(max_a <= 0.31 && min_s > -0.05) }' "$work/slave.csv" ||
      fail "the stranger's throttle or steering reached the vehicle"
    end_run
    rejected=$(summary '.foreign_writers[0].rejected')
    [[ $(summary '.foreign_writers | length') == 1 ]] || fail "the stranger was not listed"
    ((rejected >= 1000)) || fail "only $rejected of the stranger's ~3000 samples were counted"
    [[ $(summary '.rejected_commands.by_reason.not_commander') -ge $rejected ]] ||
      fail "not_commander does not count the stranger's samples"
    grep -q "ignoring driver controls from writer" "$work/slave.log" || fail "no log line"
    ;;
  max_sequence)
    start_slave 40
    start_master 40
    wait_driving
    sleep 1
    before=$(slave_time)
    hostile max-sequence
    sleep 2
    never_after "$before" stopping || fail "the master was locked out: the vehicle stopped"
    [[ $(last_value mode) == driving ]] || fail "not driving after the 2^64-1 sample"
    end_run
    [[ $(summary '.rejected_commands.by_reason.not_commander') -ge 1 ]] ||
      fail "the 2^64-1 sample was not counted"
    ;;
  estop_nan|estop_stale|estop_foreign)
    start_slave 40
    start_master 40
    wait_driving
    sleep 1
    hostile "${case_name/_/-}" --count 1
    wait_for_text "$work/slave.log" "mode emergency_stop" 5 ||
      fail "the emergency-stop flag in the $case_name sample did not stop the vehicle"
    sleep 3
    [[ $(last_value mode) == emergency_stop ]] || fail "the emergency stop did not latch"
    awk -v v="$(last_value speed_mps)" 'BEGIN { exit !(v <= 0.05) }' || fail "still moving"
    end_run
    [[ $(summary '[.stops[] | select(.cause == "emergency_stop")] | length') -ge 1 ]] ||
      fail "the summary has no emergency stop"
    ;;
  bad_values)
    start_slave 30
    hostile bad-values --count 3
    sleep 0.5
    end_run
    cat "$work/hostile.log"
    # Each kind's count (best effort: a sample may be lost on the way, never counted twice).
    expect() {
      local got
      got=$(summary ".rejected_commands.by_reason.$1")
      echo "$1: $got of $2"
      ((got <= $2 && got >= $2 - 1)) || fail "$1 counted $got times, $2 sent"
    }
    expect not_finite 6
    expect out_of_range 12
    expect wrong_vehicle 3
    expect too_old 3
    expect replayed 3
    awk -v v="$(summary '.top_speed_mps')" 'BEGIN { exit !(v < 0.05) }' || fail "the vehicle moved"
    ;;
  sigstop_slave|sigstop_master)
    start_slave 40
    start_master 40
    wait_driving
    sleep 2
    pid=$slave_pid
    [[ $case_name == sigstop_master ]] && pid=$master_pid
    kill -STOP "$pid"
    sleep 2
    kill -CONT "$pid"
    cause=loop_stall
    [[ $case_name == sigstop_master ]] && cause=link_loss
    wait_for_text "$work/slave.log" "stop cause $cause" 5 || fail "no $cause stop after SIGSTOP"
    # The stop's time from its log line (the CSV is written behind).
    resumed=$(sed -n "s/^t=\([0-9.]*\) s: mode stopping, stop cause $cause.*/\1/p" "$work/slave.log" | head -n 1)
    echo "$cause stop at t=$resumed s"
    sleep 4
    never_after "$resumed" driving || fail "the vehicle drove on after SIGCONT without a re-arm"
    end_run
    [[ $(summary "[.stops[] | select(.cause == \"$cause\")] | length") -ge 1 ]] ||
      fail "the summary does not list the $cause stop"
    ;;
  clock_ahead|clock_behind)
    command -v faketime > /dev/null || { echo "SKIP: faketime is not installed"; exit 77; }
    offset=+2s
    [[ $case_name == clock_behind ]] && offset=-2s
    start_slave 40
    # faketime moves the master's CLOCK_REALTIME (and, consistently, its monotonic clock,
    # which only the master itself reads); the slave's clocks are the host's.
    start master faketime -f "$offset" "$master" "${master_args[@]}" --duration 35
    wait_driving
    # Through the scripted drive and its re-arm at 14 s: were there a stop this host caused
    # (a link loss under load), the re-arm drives on.
    sleep 18
    end_run
    # With the stamps' 2 s offset judged against the slave's clock, every command would be
    # too old (-2 s) or from the future (+2 s); judged per writer, none is.
    for reason in too_old from_the_future; do
      [[ $(summary ".rejected_commands.by_reason.$reason") == 0 ]] ||
        fail "$reason rejections with the master's clock $offset"
    done
    accepted=$(summary '.operator_to_vehicle_latency.commands_accepted')
    ((accepted >= 1000)) || fail "only $accepted commands accepted with the master's clock $offset"
    awk -v v="$(summary '.top_speed_mps')" 'BEGIN { exit !(v > 1.0) }' ||
      fail "the vehicle did not drive with the master's clock $offset"
    echo "master's clock $offset: $accepted commands accepted, top speed $(summary '.top_speed_mps') m/s"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "PASS"
