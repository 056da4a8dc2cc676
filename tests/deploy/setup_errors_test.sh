#!/usr/bin/env bash
# Every program reports a bad setup in one style and with one exit status: the first line on
# standard error is "NAME: error: WHAT", WHAT names what failed and where (a file and key, a
# path, an option), and the status is 2 (docs/exit-statuses.md). Each case fails before any
# DDS participant or CAN socket is made.
# usage: setup_errors_test.sh SOURCE_DIR MASTER SLAVE SPY VIEW ESTOP DRIVE_EMULATOR VEHICLE_SIM CAN_DBC
set -uo pipefail
source_dir=$1 master=$2 slave=$3 spy=$4 view=$5 estop=$6 emulator=$7 vehicle_sim=$8 can_dbc=$9
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

scenario="$source_dir/deploy/scenarios/slave_drive.yaml"
printf 'not: [a, mapping\n' > "$work/broken.yaml"
missing="$work/no-such-folder"

expect() {  # CASE TEXT COMMAND...: exit 2, stderr's first line "NAME: error: ...TEXT..."
  local name=$1 text=$2
  shift 2
  local program status first
  program="$(basename "$1")"
  "$@" > "$work/out" 2> "$work/err" < /dev/null; status=$?
  first="$(head -n 1 "$work/err")"
  [[ $status -eq 2 ]] || fail "$name: exit $status, not 2 ($(cat "$work/err"))"
  [[ $first == "$program: error: "* ]] || fail "$name: stderr began '$first', not '$program: error: '"
  [[ $first == *"$text"* ]] || fail "$name: '$first' does not say '$text'"
  echo "$name: $status, $first"
}

expect master_config "$work/broken.yaml:2: YAML syntax error" \
  "$master" kinematics ik --config "$work/broken.yaml"
expect master_config_missing "$missing/platform.yaml" \
  "$master" kinematics workspace --config "$missing/platform.yaml"
expect master_run_motion "unknown motion 'spiral'" "$master" run --motion spiral
expect master_analyze_out "cannot create the output folder /dev/null/sub (--out)" \
  "$master" analyze --out /dev/null/sub
expect master_drive_profiles "$missing/profiles.xml does not exist" \
  "$master" drive --engage --duration 1 --profiles-file "$missing/profiles.xml"
expect slave_config "$work/broken.yaml:2: YAML syntax error" \
  "$slave" --config "$work/broken.yaml" --scenario "$scenario"
expect slave_log "cannot create $missing/drive.csv (--log)" \
  "$slave" --scenario "$scenario" --duration 1 --log "$missing/drive.csv"
expect slave_fault "--fault needs --sim" \
  "$slave" --can vcan-none --scenario "$scenario" --fault stall
expect slave_fault_text "nothing" "$slave" --scenario "$scenario" --fault nothing
expect spy_topic "unknown topic \"nothing\"" "$spy" echo nothing
expect spy_record_topics "unknown topic \"nothing\" in --topics" \
  "$spy" record "$work/r.mcap" --topics nothing
expect spy_replay_missing "cannot open $missing/r.mcap" "$spy" replay "$missing/r.mcap"
expect spy_profiles "$missing/profiles.xml does not exist" \
  "$spy" --profiles-file "$missing/profiles.xml" participants
expect view_config "$missing/platform.yaml" "$view" --platform-config "$missing/platform.yaml"
expect estop_station "--station master is the master's own stop" "$estop" --station master
expect emulator_fault "--fault heartbeat:7: the leg is 1..6" "$emulator" --fault heartbeat:7
expect emulator_hardware "$work/broken.yaml:2: YAML syntax error" \
  "$emulator" --hardware "$work/broken.yaml"
expect vehicle_sim_fault "nothing" \
  "$vehicle_sim" --can vcan-none --scenario "$scenario" --fault nothing
expect can_dbc_output "cannot create $missing/vehicle.dbc (--output)" \
  "$can_dbc" --output "$missing/vehicle.dbc"
((failures == 0)) || { echo "$failures failure(s)"; exit 1; }
