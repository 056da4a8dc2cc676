#!/usr/bin/env bash
# Fuzzes every target of tests/fuzz for SECONDS each (default 600), two at a time: builds the
# fuzz preset, runs each target on its committed corpus, merges what it found into a scratch
# folder and prints per target its executions, speed, coverage and findings.
#   deploy/fuzz.sh [SECONDS] [TARGET...]     e.g. deploy/fuzz.sh 60, deploy/fuzz.sh 600 ik fk
# Output under build/fuzz/runs/<target>/: log, found/ (the run's new inputs), new/ (the found
# inputs that add coverage to the committed corpus) and artifacts/ (crash-*, leak-*,
# timeout-*, oom-*). TELEOP_FUZZ_MERGE_CORPUS=1 merges new/ into tests/fuzz/corpus/<target>/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds="${1:-600}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || (( seconds == 0 )); then
  echo "usage: deploy/fuzz.sh [SECONDS > 0] [TARGET...]" >&2
  exit 2
fi
shift || true

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --parallel 2

bin=build/fuzz/tests/fuzz
runs=build/fuzz/runs
targets=("$@")
if (( ${#targets[@]} == 0 )); then
  for exe in "$bin"/fuzz_*; do targets+=("${exe##*/fuzz_}"); done
fi
for name in "${targets[@]}"; do
  if [[ ! -x "$bin/fuzz_$name" ]]; then
    echo "no fuzz target $name (built: $(ls "$bin" | grep '^fuzz_' | sed 's/^fuzz_//' | tr '\n' ' '))" >&2
    exit 2
  fi
done

run_one() {
  local name="$1" seconds="$2" bin="$3" runs="$4"
  local dir="$runs/$name" seeds="tests/fuzz/corpus/$name"
  rm -rf "$dir/new" "$dir/artifacts"
  mkdir -p "$dir/found" "$dir/artifacts" "$dir/new"
  local dict=()
  [[ -f "tests/fuzz/$name.dict" ]] && dict=(-dict="tests/fuzz/$name.dict")
  local rc=0
  "$bin/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$dir/artifacts/" "${dict[@]}" \
    "$dir/found" "$seeds" >"$dir/log" 2>&1 || rc=$?
  echo "$rc" >"$dir/rc"
  # The found inputs that add coverage beyond the committed seeds.
  cp -r "$seeds/." "$dir/new/"
  "$bin/fuzz_$name" -merge=1 "$dir/new" "$dir/found" >"$dir/merge.log" 2>&1 || true
  for seed in "$seeds"/*; do rm -f "$dir/new/${seed##*/}"; done
}
export -f run_one
printf '%s\n' "${targets[@]}" |
  xargs -P 2 -I{} bash -c 'run_one "$@"' _ {} "$seconds" "$bin" "$runs"

status=0
printf '%-16s %12s %9s %7s %7s %6s %s\n' target execs exec/s cov ft new findings
for name in "${targets[@]}"; do
  dir="$runs/$name"
  execs=$(awk '/^stat::number_of_executed_units:/ {print $2}' "$dir/log" | tail -1)
  speed=$(awk '/^stat::average_exec_per_sec:/ {print $2}' "$dir/log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$dir/log" | awk '{print $2}' | tail -1)
  ft=$(grep -o 'ft: [0-9]*' "$dir/log" | awk '{print $2}' | tail -1)
  new=$(find "$dir/new" -type f | wc -l)
  findings=$(find "$dir/artifacts" -type f | wc -l)
  printf '%-16s %12s %9s %7s %7s %6s %s\n' "$name" "${execs:-?}" "${speed:-?}" "${cov:-?}" \
    "${ft:-?}" "$new" "$findings (rc $(cat "$dir/rc"))"
  if (( findings > 0 )) || [[ "$(cat "$dir/rc")" != 0 ]]; then status=1; fi
  if [[ "${TELEOP_FUZZ_MERGE_CORPUS:-0}" == 1 ]] && (( new > 0 )); then
    cp "$dir/new"/* "tests/fuzz/corpus/$name/"
  fi
done
(( status == 0 )) || echo "findings: see $runs/<target>/log and artifacts/ (tests/fuzz/README.md)" >&2
exit "$status"
