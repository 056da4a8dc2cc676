# Shared by the system tests (tests/system): master, slave and tools as separate processes.
# They source it; it sources tests/uml/lib.sh for fail and tests/support/dds_domains.sh.
# shellcheck source=../uml/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/../uml/lib.sh"
# Their DDS domains come from the allocator: teleop_reserve_dds_domain VAR.
# shellcheck source=../support/dds_domains.sh
source "$(dirname "${BASH_SOURCE[0]}")/../support/dds_domains.sh"

work=$(mktemp -d "${TMPDIR:-/tmp}/teleop-system.XXXXXX")
started_pids=()

# start NAME CMD...: CMD in the background, its output in $work/NAME.log; pid in NAME_pid.
start() {
  local name=$1
  shift
  "$@" > "$work/$name.log" 2>&1 &
  printf -v "${name}_pid" '%s' "$!"
  started_pids+=("$!")
}

# Everything a test started ends with it, whatever path it leaves by; the logs stay on failure.
cleanup() {
  local status=$?
  for pid in "${started_pids[@]}"; do kill -9 "$pid" 2> /dev/null; done
  wait 2> /dev/null
  if [[ $status -ne 0 ]]; then
    for log in "$work"/*.log; do
      [[ -f $log ]] || continue
      echo "---- $(basename "$log") (last 40 lines)"
      tail -n 40 "$log"
    done
  fi
  [[ ${TELEOP_KEEP:-0} == 1 ]] && echo "kept $work" || rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT

now_s() { date +%s.%N; }

# wait_for_text FILE TEXT SECONDS: waits until FILE has a line containing TEXT, bounded in
# time rather than in tries (inside user-mode Linux one try of wait_for_line takes ten times
# its 25 ms).
wait_for_text() {
  local file=$1 text=$2 deadline=$((SECONDS + $3))
  while ((SECONDS < deadline)); do
    grep -qF -- "$text" "$file" 2> /dev/null && return 0
    sleep 0.025
  done
  return 1
}

# wait_exit PID SECONDS: waits, bounded, for PID to end; its status in exit_status (or fails).
wait_exit() {
  local pid=$1 limit=$2 deadline=$((SECONDS + $2))
  while ((SECONDS < deadline)); do
    if ! kill -0 "$pid" 2> /dev/null; then
      wait "$pid"
      exit_status=$?
      return 0
    fi
    sleep 0.05
  done
  fail "process $pid still running after $limit s"
}

# csv_column FILE NAME: the 1-based index of column NAME in FILE's header.
csv_column() {
  head -n 1 "$1" | tr ',' '\n' | grep -nx -- "$2" | cut -d: -f1
}

# stop_cleanly PID SECONDS WHAT: SIGTERM, then WHAT must end within SECONDS with status 0.
stop_cleanly() {
  kill -TERM "$1"
  wait_exit "$1" "$2"
  [[ $exit_status -eq 0 ]] || fail "$3 exited with $exit_status"
}

# check_stop CSV CAUSE [REARM_T]: the slave's cycle log after its first stop for CAUSE (its
# stop_cause column: link_loss, dead_man_released): the vehicle reaches a standstill within
# the controlled stop's time (speed / its deceleration of slave.yaml, 2.5 m/s^2) plus 1 s of
# margin for this shared machine, and does not drive again before slave time REARM_T
# (default: never). Prints the figures.
check_stop() {
  local csv=$1 stop_cause=$2 rearm_t=${3:-inf}
  local t mode cause speed
  t=$(csv_column "$csv" t_s)
  mode=$(csv_column "$csv" mode)
  cause=$(csv_column "$csv" stop_cause)
  speed=$(csv_column "$csv" speed_mps)
  awk -F, -v t="$t" -v m="$mode" -v c="$cause" -v v="$speed" -v rearm="$rearm_t" \
    -v why="$stop_cause" '
    NR == 1 { next }
    !seen && $c == why { seen = 1; t0 = $t; v0 = $v; next }
    seen && !stopped && $v <= 0.05 { stopped = 1; t1 = $t }
    seen && $m == "driving" && drove == "" { drove = $t }
    END {
      if (!seen) { printf "FAIL: no %s stop in the slave log\n", why; exit 1 }
      if (!stopped) { printf "FAIL: the vehicle never came to a standstill after the %s stop\n", why; exit 1 }
      bound = v0 / 2.5 + 1.0
      printf "%s stop at t=%.3f s from %.2f m/s, standstill %.3f s later (bound %.2f s)\n", why, t0, v0, t1 - t0, bound
      if (t1 - t0 > bound) { print "FAIL: the stop took longer than the bound"; exit 1 }
      if (drove != "" && (rearm == "inf" || drove + 0 < rearm + 0)) {
        printf "FAIL: the vehicle drove again at t=%s s before the re-arm\n", drove; exit 1
      }
      if (drove != "") printf "driving again at t=%s s, after the re-arm\n", drove
    }' "$csv"
}
