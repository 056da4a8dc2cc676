#!/usr/bin/env bash
# Runs the benchmark executables of a build and writes their figures, with the machine, the
# date and the load they ran under, to docs/benchmarks.md. The benchmarks are never run by
# ctest; this script is how they are run on purpose.
#
#   tests/bench/report.sh [--build DIR] [--out FILE] [--loop-seconds S] [--quick]
#
# --build DIR        build tree holding tests/bench (default build/default)
# --out FILE         report to write (default docs/benchmarks.md of the source tree)
# --loop-seconds S   how long platform_loop_bench runs the 1 kHz loop (default 30)
# --quick            fewer repetitions and samples (a check of the script, not figures to keep)
#
# Every run is bounded: the Google benchmarks by their minimum time and repetition count, the
# others by their sample counts, and each by a time limit after which the report says that it
# was stopped. DDS benchmarks use the loopback profile and their own domains (dds_bench 200
# and 201, e2e_latency_bench 203, security_bench 160 and up, view_cost.sh 23).
set -euo pipefail

source_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build_dir="${source_dir}/build/default"
out="${source_dir}/docs/benchmarks.md"
loop_seconds=30
repetitions=5
min_time=0.2
dds_round_trips=2000
e2e_samples=5000
security_samples=1000

usage() { sed -n '6,11p' "$0" | sed 's/^# \{0,1\}//' >&2; exit "$1"; }
value() { (($# >= 2)) || { echo "report.sh: $1 needs a value" >&2; usage 2; }; }
while (($#)); do
  case "$1" in
    --build) value "$@"
             build_dir="$(cd "$2" 2>/dev/null && pwd)" ||
               { echo "report.sh: no build tree $2" >&2; exit 2; }
             shift 2 ;;
    --out) value "$@"; out="$2"; shift 2 ;;
    --loop-seconds) value "$@"; loop_seconds="$2"; shift 2 ;;
    --quick) repetitions=2; min_time=0.02; loop_seconds=3; dds_round_trips=200
             e2e_samples=300; security_samples=100; shift ;;
    -h|--help) usage 0 ;;
    *) echo "report.sh: unknown argument $1" >&2; usage 2 ;;
  esac
done
if ! [[ "$loop_seconds" =~ ^[0-9]+$ ]] || ((10#$loop_seconds < 1 || 10#$loop_seconds > 600)); then
  echo "report.sh: --loop-seconds must be a whole number in 1..600" >&2; exit 2
fi
bench_dir="${build_dir}/tests/bench"
[[ -d "$bench_dir" ]] || { echo "report.sh: no benchmarks in ${bench_dir} (build first)" >&2; exit 2; }
command -v jq >/dev/null || { echo "report.sh: jq is needed (deploy/debian-packages.txt)" >&2; exit 2; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
body="${work}/body.md"
: >"$body"

load() { cut -d' ' -f1-3 /proc/loadavg; }
# The highest 1-minute load average seen before or after a benchmark.
peak_load=0
note_load() { peak_load="$(awk -v a="$peak_load" -v b="$(cut -d' ' -f1 /proc/loadavg)" 'BEGIN { print (b > a ? b : a) }')"; }

# run NAME LIMIT_S OUTPUT_FILE ARGS...: runs one benchmark under a time limit and notes in the
# report how long it took and the load before and after; returns its exit status.
run() {
  local name="$1" limit="$2" output="$3"; shift 3
  local exe="${bench_dir}/${name}" start status=0
  [[ -x "$exe" ]] || exe="${source_dir}/tests/bench/${name}"  # the scripts beside this one
  if [[ ! -x "$exe" ]]; then
    printf '\n## %s\n\nNot built in this tree.\n' "$name" >>"$body"
    return 1
  fi
  echo "report.sh: running ${name} $* (at most ${limit} s)" >&2
  local before; before="$(load)"; note_load
  start=$SECONDS
  timeout --kill-after=10 "$limit" "$exe" "$@" >"$output" 2>"${output}.err" || status=$?
  note_load
  printf '\n## %s\n\n`%s %s`: %d s, load average %s before, %s after' \
    "$name" "$name" "$*" $((SECONDS - start)) "$before" "$(load)" >>"$body"
  if ((status == 124 || status == 137)); then
    printf '; stopped at the %d s limit.\n' "$limit" >>"$body"
  elif ((status != 0)); then
    printf '; exit status %d:\n\n```\n%s\n```\n' "$status" "$(tail -n 5 "${output}.err")" >>"$body"
  else
    printf '.\n' >>"$body"
  fi
  return "$status"
}

# A Google benchmark: medians of the repetitions as a table, with the user counters.
google() {
  local name="$1" json="${work}/$1.json"
  run "$name" 600 "$json" --benchmark_format=json --benchmark_repetitions="$repetitions" \
    --benchmark_report_aggregates_only=true --benchmark_min_time="$min_time" || return 0
  {
    printf '\nMedians of %d repetitions (at least %s s each).\n\n' "$repetitions" "$min_time"
    printf '| benchmark | wall | CPU | counters |\n| --- | --- | --- | --- |\n'
    jq -r 'def num: if . == floor then . elif fabs >= 0.01 then (. * 1e4 | round / 1e4)
                   else (. * 1e12 | round / 1e12) end;
      .benchmarks[] | select(.aggregate_name == "median") |
      (del(.name, .family_index, .per_family_instance_index, .run_name, .run_type,
           .repetitions, .threads, .aggregate_name, .aggregate_unit, .iterations,
           .real_time, .cpu_time, .time_unit, .repetition_index)) as $counters |
      "| `\(.run_name)` | \(.real_time * 100 | round / 100) \(.time_unit) | " +
      "\(.cpu_time * 100 | round / 100) \(.time_unit) | " +
      ($counters | to_entries | map("\(.key) \(.value | num)") | join(", ")) + " |"' \
      "$json"
  } >>"$body"
}

# A benchmark that prints its own tables and lines: its output as it printed it.
verbatim() {
  local name="$1" limit="$2" text="${work}/$1.txt"; shift 2
  run "$name" "$limit" "$text" "$@" || true
  # Markdown tables pass through as tables; every other line is kept in a code block.
  awk 'BEGIN { code = 0 }
       /^\|/ { if (code) { print "```"; code = 0 } print; next }
       /^[[:space:]]*$/ { if (code) { print "```"; code = 0 } print ""; next }
       { if (!code) { print ""; print "```"; code = 1 } print }
       END { if (code) print "```" }' "$text" >>"$body"
}

google kinematics_bench
google dynamics_bench
google platform_bench
verbatim platform_loop_bench $((loop_seconds + 60)) "$loop_seconds"
verbatim dds_bench 600 "$dds_round_trips"
verbatim e2e_latency_bench 900 --samples "$e2e_samples"
verbatim security_bench 900 --samples "$security_samples" --discoveries 3
if command -v node >/dev/null && command -v chromium >/dev/null; then
  verbatim view_cost.sh 300 "$build_dir"
else
  printf '\n## view_cost.sh\n\nNot run: it needs `node` and `chromium`.\n' >>"$body"
fi

cpu="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1)"
commit="$(git -C "$source_dir" rev-parse --short HEAD 2>/dev/null || echo unknown)"
build_type="$(sed -n 's/^CMAKE_BUILD_TYPE:STRING=//p' "${build_dir}/CMakeCache.txt" 2>/dev/null || true)"
mkdir -p "$(dirname "$out")"
{
  printf '# Benchmarks\n\n'
  printf 'Written by `tests/bench/report.sh`; do not edit by hand: run the script again.\n\n'
  printf '| | |\n| --- | --- |\n'
  printf '| date | %s |\n' "$(date -u '+%Y-%m-%d %H:%M UTC')"
  printf '| machine | %s, %s cores, %s |\n' "${cpu:-unknown CPU}" "$(nproc)" "$(uname -srm)"
  printf '| build | `%s` (%s), commit %s |\n' "${build_dir#"${source_dir}/"}" "${build_type:-?}" "$commit"
  printf '| load average (1, 5, 15 min) | %s at the end, 1-minute peak %s; each benchmark notes its own below |\n' \
    "$(load)" "$peak_load"
  if awk -v l="$peak_load" -v n="$(nproc)" 'BEGIN { exit !(l >= n / 2) }'; then
    printf '\nThe machine was busy with other work during this run (a load average of %s on %s cores):\n' \
      "$peak_load" "$(nproc)"
    printf 'the figures are those of a loaded host, not of a quiet one.\n'
  fi
  printf '\nOn a machine that other work keeps busy the CPU time is the figure to read for the\n'
  printf 'computations: the wall time then also counts the waits for a core. Latencies and loop\n'
  printf 'jitter measured under load are upper bounds of what a quiet, real-time-tuned machine gives.\n'
  printf 'What each benchmark measures is said in its source (`tests/bench/*.cpp`).\n'
  sed "s|${source_dir}/||g" "$body"  # paths relative to the source tree
} >"$out"
echo "report.sh: wrote ${out}" >&2
