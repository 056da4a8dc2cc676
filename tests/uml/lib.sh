# Shared by the test scripts that run inside user-mode Linux; they source it.

fail() { echo "FAIL: $*"; exit 1; }

# wait_for_line FILE TEXT [TRIES]: waits, bounded (TRIES x 25 ms, default 400: about 10 s),
# until FILE has a line containing TEXT. FILE may not exist yet.
wait_for_line() {
  local file=$1 text=$2 tries=${3:-400}
  for _ in $(seq 1 "$tries"); do
    grep -qF -- "$text" "$file" 2> /dev/null && return 0
    sleep 0.025
  done
  return 1
}

# start_candump BUS LOG [OPTION...]: candump -L (and the options) of BUS into LOG in the
# background (its pid in candump_pid); returns once candump has recorded a marker frame
# 7FF#A5, sent until then.
start_candump() {
  local bus=$1 log=$2
  shift 2
  candump -L "$@" "$bus" > "$log" &
  candump_pid=$!
  for _ in $(seq 1 400); do
    cansend "$bus" 7FF#A5
    grep -qF "7FF#A5" "$log" && return 0
    sleep 0.025
  done
  fail "candump never logged the marker frame"
}

# stretched_slave_config SRC DEST SCALE: the slave configuration SRC with can.timeout_scale set
# to SCALE, written to DEST. User-mode Linux on a loaded host stalls a process for hundreds of
# milliseconds at times (measured: cycles up to 0.6 s), far beyond the protocol's 50 ms
# timeouts; a test about behaviour, not timing, stretches every CAN timeout on both sides by
# the same factor (the config's can.timeout_scale, meant for exactly this; the emulator's
# --timeout-scale). Everything else stays the shipped configuration.
stretched_slave_config() {
  sed "s/^  timeout_scale: .*/  timeout_scale: $3/" "$1" > "$2"
  grep -qF "timeout_scale: $3" "$2" || fail "cannot set timeout_scale in $2"
}
