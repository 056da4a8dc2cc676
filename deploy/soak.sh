#!/usr/bin/env bash
# The soak run: the whole system on the simulated plant for MINUTES minutes, its scenario
# looping (deploy/scenarios/soak_cycle.yaml repeated back to back: drive, stop, drive, the
# operator's emergency stop, release, reset, re-arm) while an e-stop station engages and
# releases once a cycle as well. Every 10 s it records each process's resident memory
# (VmRSS), open file descriptors and CPU time, and each sample stream's count and gaps.
#   deploy/soak.sh MINUTES [BUILD_DIR]     (BUILD_DIR: build/default, else build/ci)
# Environment: TELEOP_SOAK_DOMAIN (DDS domain, default 184), TELEOP_SOAK_OUT (run folder,
# default runs/soak-<UTC time>).
# The run folder gets one CSV per process (resources_NAME.csv: t_s,rss_kb,fds,cpu_s), streams.csv
# (t_s,topic,total,gaps,reorderings,duplicates: the spy's hz of each stream), the processes'
# logs and summaries, and verdict.txt. Exit status 0 when every bound held, 1 when one did
# not (the verdict names it), 2 on bad usage.
#
# The bounds, measured from the sample at the end of the first minute (when discovery, the
# DDS pools and the first cycles' lazily grown buffers are done) to the last sample:
# - resident memory of each process grows by at most 1024 kB plus 256 kB a minute: the
#   allocator's fragmentation and Fast DDS's lazily allocated pools move RSS by a few
#   hundred kB either way; a leak of one allocation per cycle or per sample
#   (100 Hz to 1 kHz) grows by megabytes a minute and crosses it within the 3-minute run.
# - open file descriptors of each process do not grow at all (no process opens files or
#   sockets in its steady state; one descriptor leaked per cycle or per e-stop shows).
# - no stream has a gap: every sequence number of the vehicle state, driver controls, platform
#   state, ranges and health streams reaches the spy (loopback and shared memory, no loss
#   expected even on a loaded host), and every stream keeps flowing (a sample in each 10 s
#   window).
# CPU time and the loops' overruns are recorded and reported, not judged: they depend on the
# host's load (the slave's and the master's summaries give the overruns).
set -uo pipefail
usage() { echo "usage: $0 MINUTES [BUILD_DIR]   (MINUTES: a whole number, at least 2)" >&2; exit 2; }
[[ $# -ge 1 && $# -le 2 ]] || usage
minutes=$1
[[ $minutes =~ ^[0-9]+$ ]] && ((minutes >= 2)) || usage
cd "$(dirname "${BASH_SOURCE[0]}")/.."
if [[ $# -eq 2 ]]; then
  bin=$2
elif [[ -x build/default/slave/teleop-slave ]]; then
  bin=build/default
else
  bin=build/ci
fi
for exe in slave/teleop-slave master/teleop-master master/estop/teleop-estop spy/teleop-spy; do
  [[ -x $bin/$exe ]] || { echo "$0: $bin/$exe is not built" >&2; exit 2; }
done
command -v jq > /dev/null || { echo "$0: jq is not installed (deploy/install-deps.sh)" >&2; exit 2; }
domain=${TELEOP_SOAK_DOMAIN:-184}
run=${TELEOP_SOAK_OUT:-runs/soak-$(date -u +%Y%m%dT%H%M%SZ)}
[[ ! -e $run/verdict.txt ]] || { echo "$0: $run holds an earlier soak: give a new TELEOP_SOAK_OUT" >&2; exit 2; }
mkdir -p "$run" || exit 2
cycle=deploy/scenarios/soak_cycle.yaml
streams=(vehicle_state driver_controls platform_state ranges health)
window_s=10

pids=()
names=()
cleanup() {
  local status=$?
  exec 3>&- 2> /dev/null || true
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2> /dev/null || true; done
  sleep 1
  for pid in "${pids[@]}"; do kill -9 "$pid" 2> /dev/null || true; done
  wait 2> /dev/null || true
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The looping scenario: the cycle's timeline repeated with its times shifted, for the soak's
# length plus the margins below.
total_s=$((minutes * 60))
master_s=$((total_s + 5))
slave_s=$((master_s + 10))
scenario=$run/soak_scenario.yaml
awk -v until_s="$slave_s" '
  BEGIN { n = 0 }
  /^duration_s:/ { cycle_s = $2; print "duration_s: " until_s; next }
  /^timeline:/ { print; timeline = 1; next }
  !timeline { print; next }
  /^ *event_[0-9]+: *\{ *time_s: *[0-9.]+ *,/ {
    line = $0; sub(/^ *event_[0-9]+: *\{ *time_s: *[0-9.]+ *,/, "", line)
    t = $0; sub(/^ *event_[0-9]+: *\{ *time_s: */, "", t); sub(/ *,.*/, "", t)
    event_t[n] = t + 0; event_rest[n] = line; ++n; next
  }
  /^ *(#.*)?$/ { next }
  { print "soak: an event of the cycle is not one line {time_s: T, ...}: " $0 > "/dev/stderr"; bad = 1; exit 1 }
  END {
    if (bad) exit 1
    if (cycle_s <= 0 || n == 0) { print "soak: the cycle has no duration_s or no timeline" > "/dev/stderr"; exit 1 }
    k = 0
    for (start = 0; start < until_s; start += cycle_s)
      for (i = 0; i < n; ++i)
        if (start + event_t[i] <= until_s) printf "  event_%d: {time_s: %g,%s\n", ++k, start + event_t[i], event_rest[i]
  }' "$cycle" > "$scenario" || exit 2
cycle_s=$(awk '/^duration_s:/ {print $2; exit}' "$cycle")

# launch NAME INPUT CMD...: CMD in the background reading INPUT, its output in NAME.log.
launch() {
  local name=$1 input=$2
  shift 2
  "$@" < "$input" > "$run/$name.log" 2>&1 &
  pids+=("$!")
  names+=("$name")
}

launch slave /dev/null "$bin/slave/teleop-slave" --sim --dds --domain "$domain" --scenario "$scenario" \
  --duration "$slave_s" --log "$run/slave.csv" --summary "$run/slave_summary.json"
for topic in "${streams[@]}"; do
  launch "spy_$topic" /dev/null "$bin/spy/teleop-spy" --domain "$domain" hz "$topic" --json \
    --window "$window_s" --duration "$((slave_s + 5))"
done
# The station reads its commands from a FIFO that this script holds open (fd 3, opened for
# reading and writing so that neither side waits for the other).
mkfifo "$run/estop.in" || exit 2
exec 3<> "$run/estop.in"
launch estop "$run/estop.in" "$bin/master/estop/teleop-estop" --domain "$domain" \
  --station soak@local --start-released
launch master /dev/null "$bin/master/teleop-master" drive --engage --domain "$domain" \
  --driver-scenario "$scenario" --duration "$master_s" --out "$run/master" \
  --control-socket none --gnuplot none
# The processes whose resources are sampled (the spies: the first one stands for all).
watched=(slave master estop spy_vehicle_state)
watched_pid() {
  local i
  for i in "${!names[@]}"; do
    if [[ ${names[$i]} == "$1" ]]; then echo "${pids[$i]}"; fi
  done
  return 0
}
for name in "${watched[@]}"; do echo "t_s,rss_kb,fds,cpu_s" > "$run/resources_$name.csv"; done
echo "t_s,topic,total,gaps,reorderings,duplicates" > "$run/streams.csv"
ticks=$(getconf CLK_TCK)

sample() {
  local t=$1 name pid rss fds cpu
  for name in "${watched[@]}"; do
    pid=$(watched_pid "$name")
    [[ -r /proc/$pid/status ]] || continue
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2> /dev/null) || continue
    fds=$(find "/proc/$pid/fd" -mindepth 1 -maxdepth 1 2> /dev/null | wc -l)
    # utime and stime are fields 14 and 15; the command name (field 2) may hold spaces.
    cpu=$(sed -E 's/^.*\) //' "/proc/$pid/stat" 2> /dev/null |
      awk -v hz="$ticks" '{printf "%.2f", ($12 + $13) / hz}') || continue
    if [[ -n $rss ]]; then echo "$t,$rss,$fds,$cpu" >> "$run/resources_$name.csv"; fi
  done
  for topic in "${streams[@]}"; do
    tail -n 1 "$run/spy_$topic.log" 2> /dev/null | jq -r --arg t "$t" --arg topic "$topic" \
      'select(.total != null) | [$t, $topic, .total, .gaps, .reorderings, .duplicates] | @csv' \
      2> /dev/null | tr -d '"' >> "$run/streams.csv" || true
  done
}

echo "soak: $minutes min on domain $domain, run folder $run (cycle ${cycle_s} s)"
start=$SECONDS
next_sample=$window_s
estop_at=$((cycle_s / 2))
estop_engaged=0
master_pid=$(watched_pid master)
while ((SECONDS - start < total_s)) && kill -0 "$master_pid" 2> /dev/null; do
  sleep 1
  elapsed=$((SECONDS - start))
  # The station engages once a cycle for 2 s, at a phase that drifts against the scenario's
  # (the master homes first), so that over the soak it lands in every part of the cycle.
  if ((elapsed >= estop_at)); then
    if ((estop_engaged == 0)); then
      echo engage >&3; estop_engaged=1; estop_at=$((elapsed + 2))
    else
      echo release >&3; estop_engaged=0; estop_at=$((elapsed + cycle_s + 1))
    fi
  fi
  if ((elapsed >= next_sample)); then
    sample "$elapsed"
    next_sample=$((next_sample + window_s))
  fi
done
((estop_engaged == 0)) || echo release >&3
ended_early=0
if ! kill -0 "$master_pid" 2> /dev/null; then
  # The master ended before its time: the others need not run on to theirs.
  ended_early=1
  for pid in "${pids[@]}"; do [[ $pid == "$master_pid" ]] || kill -TERM "$pid" 2> /dev/null || true; done
fi

# The master parks after its --duration, the slave and the spies end after theirs.
master_status=0
wait "$master_pid" || master_status=$?
slave_status=0
wait "$(watched_pid slave)" || slave_status=$?
echo quit >&3
exec 3>&-
for topic in "${streams[@]}"; do wait "$(watched_pid "spy_$topic")" || true; done
estop_pid=$(watched_pid estop)
for _ in $(seq 50); do kill -0 "$estop_pid" 2> /dev/null || break; sleep 0.1; done
kill -TERM "$estop_pid" 2> /dev/null || true
wait "$estop_pid" || true

deploy/soak-verdict.sh "$run" "$master_status" "$slave_status" "$ended_early" "$minutes"
