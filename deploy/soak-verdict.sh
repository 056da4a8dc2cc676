#!/usr/bin/env bash
# The verdict of a soak run (deploy/soak.sh, which calls it; it also re-judges a kept run
# folder): reads the run folder's per-process CSVs, streams.csv and the summaries, prints the
# figures and writes them with the verdict to RUN/verdict.txt. The bounds are explained in
# deploy/soak.sh.
#   deploy/soak-verdict.sh RUN [MASTER_STATUS SLAVE_STATUS ENDED_EARLY MINUTES]
# Exit status 0 when every bound held, 1 when one did not.
set -uo pipefail
[[ $# -eq 1 || $# -eq 5 ]] || { echo "usage: $0 RUN [MASTER_STATUS SLAVE_STATUS ENDED_EARLY MINUTES]" >&2; exit 2; }
run=$1 master_status=${2:-0} slave_status=${3:-0} ended_early=${4:-0}
[[ -d $run ]] || { echo "$0: $run is not a run folder" >&2; exit 2; }
baseline_s=60
rss_fixed_kb=1024
rss_per_min_kb=256
failures=()
out=$run/verdict.txt
: > "$out"
say() { echo "$*" | tee -a "$out"; }

say "soak of $run"
for csv in "$run"/resources_*.csv; do
  [[ -f $csv ]] || continue
  name=$(basename "$csv" .csv)
  name=${name#resources_}
  line=$(awk -F, -v b="$baseline_s" -v fixed="$rss_fixed_kb" -v per="$rss_per_min_kb" '
    NR == 1 { next }
    { t = $1; rss = $2; fds = $3; cpu = $4; ++rows }
    rows == 1 { cpu0 = cpu; t0 = t }
    !based && t >= b { based = 1; bt = t; brss = rss; bfds = fds; maxfds = fds }
    based { if (fds > maxfds) maxfds = fds; lt = t; lrss = rss; lfds = fds; lcpu = cpu; if (rss > peak) peak = rss }
    END {
      if (!based || lt <= bt) { print "short"; exit }
      bound = fixed + per * (lt - bt) / 60
      growth = lrss - brss
      cpu_pct = (lt > t0) ? 100 * (lcpu - cpu0) / (lt - t0) : 0
      printf "%d %d %d %d %d %d %d %d %.1f %d\n", bt, lt, brss, lrss, growth, bound, bfds, lfds, cpu_pct, maxfds
    }' "$csv")
  if [[ $line == short || -z $line ]]; then
    say "  $name: too few samples after the first minute"
    failures+=("$name: too few samples")
    continue
  fi
  read -r bt lt brss lrss growth bound bfds lfds cpu_pct maxfds <<< "$line"
  say "  $name: RSS ${brss} kB at ${bt} s -> ${lrss} kB at ${lt} s (growth ${growth} kB, bound ${bound} kB);" \
    "fds ${bfds} -> ${lfds} (max ${maxfds}); CPU ${cpu_pct}% of one core"
  ((growth <= bound)) || failures+=("$name: RSS grew by $growth kB (bound $bound kB)")
  ((lfds <= bfds)) || failures+=("$name: open descriptors grew from $bfds to $lfds")
done

# The streams, from the spies' own 10 s windows (streams.csv samples them for the record):
# the last window's totals, and the windows without a sample after the first minute (the
# last window, cut short by the end of the drive, does not count). A spy's log starts with
# its warnings while it waits for the first sample; its windows are the JSON lines.
for log in "$run"/spy_*.log; do
  [[ -f $log ]] || continue
  topic=$(basename "$log" .log)
  topic=${topic#spy_}
  line=$(grep '^{' "$log" | jq -rs --argjson b "$baseline_s" '
    map(select(.total != null)) as $w
    | if ($w | length) == 0 then "0 0 0 0 0 0" else
      ($w[-1]) as $l
      | [($w | length), $l.total, $l.gaps, $l.reorderings, $l.duplicates,
         ([$w[:-1][] | select(.samples == 0)] | length)
         - ([$w[:($b / 10)][]? | select(.samples == 0)] | length)]
      | map(tostring) | join(" ") end' 2> /dev/null)
  [[ -n $line ]] || line="0 0 0 0 0 0"
  read -r rows total gaps reord dup stalls <<< "$line"
  say "  stream $topic: $total samples, $gaps gaps, $reord reorderings, $dup duplicates," \
    "$stalls windows without a sample after the first minute ($rows windows of 10 s)"
  ((rows > 0)) || failures+=("$topic: no report from the spy")
  # The spy tells health streams apart by system id alone, and the master (platform 1) and
  # the slave (vehicle 1) share id 1: their heartbeats interleave as one stream, whose gaps
  # and reorderings are not losses. Health is judged by its flow only.
  [[ $topic == health ]] || ((gaps == 0)) || failures+=("$topic: $gaps gaps")
  ((stalls <= 0)) || failures+=("$topic: $stalls 10 s windows without a sample")
done

if [[ -s $run/slave_summary.json ]]; then
  say "  slave: $(jq -r '"\(.stops | length) stops (\([.stops[].cause] | group_by(.) | map("\(.[0]) \(length)") | join(", "))), distance \(.distance_m | round) m, final mode \(.final_mode)"' "$run/slave_summary.json")"
fi
overruns=$(grep -h "^teleop-slave: loop cycles" "$run/slave.log" 2> /dev/null | sed 's/^teleop-slave: //')
[[ -z $overruns ]] || say "  slave loop: $overruns"
master_json=$(ls "$run"/master*/master_summary.json 2> /dev/null | head -n 1)
if [[ -n $master_json ]]; then
  say "  master: $(jq -r '"loop \(.loop.cycles) cycles, \(.loop.overruns) overruns; end \(.end_reason), parked \(.parked_at_end); faults \(.latched_faults | join(",") | if . == "" then "none" else . end)"' "$master_json")"
else
  failures+=("master: no master_summary.json")
fi
say "  exit status: master $master_status, slave $slave_status"
# 4: the master saw stops its operator did not command (the station's), which the soak makes.
[[ $master_status -eq 0 || $master_status -eq 4 ]] || failures+=("teleop-master exited with $master_status")
[[ $slave_status -eq 0 ]] || failures+=("teleop-slave exited with $slave_status")
[[ $ended_early -eq 0 ]] || failures+=("the master ended before the soak's time")

if [[ ${#failures[@]} -eq 0 ]]; then
  say "verdict: PASS"
  exit 0
fi
for f in "${failures[@]}"; do say "  FAIL: $f"; done
say "verdict: FAIL"
exit 1
