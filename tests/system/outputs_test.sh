#!/bin/bash
# Every output of every binary against a full disk: /dev/full, and a 64 KiB tmpfs mounted in a
# private mount namespace (unshare -m). Each case asserts that the message names the file and
# that the exit status is the documented one (docs/exit-statuses.md): 6 for an output that
# failed while written, 2 for one that cannot be created before the run starts.
#
#   outputs_test.sh MASTER SLAVE SPY CAN_DBC SOURCE_DIR
# Two DDS domains from the allocator (the drive's, the slave's that the spy reads). Needs root
# for the mount namespace (exit 77, skipped, without it).
set -uo pipefail

if [[ -z ${TELEOP_OUTPUTS_NAMESPACE:-} ]]; then
  unshare -m --propagation private true 2> /dev/null || { echo "SKIP: no mount namespace"; exit 77; }
  TELEOP_OUTPUTS_NAMESPACE=1 exec unshare -m --propagation private bash "$0" "$@"
fi

master=$1 slave=$2 spy=$3 dbc=$4 src=$5
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
teleop_reserve_dds_domain domain || exit 1
teleop_reserve_dds_domain spy_domain || exit 1
scenario=$src/deploy/scenarios/demo.yaml
full=$work/full
mkdir -p "$full"
# The tmpfs goes before lib.sh's cleanup removes $work (the namespace ends with the script).
trap 'status=$?; umount -l "$full" 2> /dev/null; (exit $status); cleanup' EXIT

# A fresh, empty 64 KiB file system at $full (the previous case's files gone).
fresh_tmpfs() {
  mountpoint -q "$full" && umount "$full"
  mount -t tmpfs -o size=64k tmpfs "$full" || fail "cannot mount a tmpfs"
}

# expect NAME STATUS TEXT CMD...: runs CMD (bounded by the binaries' own --duration), its
# outputs in $work/NAME.out and .err; asserts the exit status and that what it said has TEXT
# (standard error; for `drive`, whose log and verdict line are its standard output, either).
expect() {
  local name=$1 status=$2 text=$3
  shift 3
  "$@" > "$work/$name.out" 2> "$work/$name.err"
  local got=$?
  [[ $got == "$status" ]] || fail "$name: exit $got, expected $status; stderr: $(tail -5 "$work/$name.err")"
  local said=$work/$name.err
  [[ $name == master_drive* ]] && said="$work/$name.out $work/$name.err"
  # shellcheck disable=SC2086  # two files for drive
  grep -qF -- "$text" $said || fail "$name: it does not say \"$text\": $(tail -5 $said)"
  echo "ok: $name: exit $status, \"$text\""
}

slave_run=("$slave" --sim --scenario "$scenario" --duration 1.5 --priority 0)
enospc="failed: No space left on device"

# The slave: its logs fail, the vehicle runs on to the end of the run, the lost rows counted.
expect slave_log_devfull 6 "writing /dev/full (--log) $enospc" "${slave_run[@]}" --log /dev/full
grep -q "rows lost" "$work/slave_log_devfull.err" || fail "slave --log: the lost rows are not counted"
grep -q "end t=" "$work/slave_log_devfull.out" || fail "slave --log: the run did not go on to its end"
expect slave_can_log_devfull 6 "writing /dev/full (the CAN log) $enospc" "${slave_run[@]}" --can-log /dev/full
expect slave_summary_devfull 6 "writing /dev/full (--summary) $enospc" "${slave_run[@]}" --summary /dev/full
fresh_tmpfs
expect slave_log_tmpfs 6 "writing $full/slave.csv (--log) $enospc" "${slave_run[@]}" --log "$full/slave.csv"
fresh_tmpfs
head -c 48K /dev/zero > "$full/filler"  # 1.5 s of frames would fit in 64 KiB
expect slave_can_log_tmpfs 6 "writing $full/can.log (the CAN log) $enospc" "${slave_run[@]}" --can-log "$full/can.log"
# A summary that cannot be created is found before the run, not after it.
expect slave_summary_missing_folder 2 "cannot create $work/no-such-folder/summary.json (--summary)" \
  "${slave_run[@]}" --summary "$work/no-such-folder/summary.json"
! grep -q "end t=" "$work/slave_summary_missing_folder.out" || fail "slave --summary: the run started before the summary's path was checked"

# The master's run folder: the run goes on to park, then exit 6 naming the file.
fresh_tmpfs
expect master_run_tmpfs 6 "writing $full/run/circle.csv (--out) $enospc" \
  "$master" run --motion circle --duration 2 --out "$full/run"
grep -q "parked at the end: yes" "$work/master_run_tmpfs.out" || fail "master run: did not park after the CSV failed"
fresh_tmpfs
expect master_drive_tmpfs 6 "writing $full/drive/" \
  "$master" drive --engage --duration 3 --domain "$domain" --control-socket none --gnuplot /nonexistent \
  --out "$full/drive"
grep -q "drive: exit 6: the run folder could not be written in full" "$work/master_drive_tmpfs.out" ||
  fail "master drive: the last line does not say why: $(tail -2 "$work/master_drive_tmpfs.out")"
# A run folder on a file system that is full already is refused before anything moves.
fresh_tmpfs
head -c 1M /dev/zero > "$full/filler" 2> /dev/null
expect master_drive_full_before 2 "writing $full/drive/platform.csv (--out) $enospc" \
  "$master" drive --engage --duration 3 --domain "$domain" --control-socket none --gnuplot /nonexistent \
  --out "$full/drive"
fresh_tmpfs
expect master_analyze_tmpfs 6 "writing $full/analyze/y-sine.csv (--out) $enospc" \
  "$master" analyze --motion y-sine --cycles 0.5 --gnuplot '' --out "$full/analyze"
expect master_analyze_stdout 6 "writing standard output failed: No space left on device" \
  bash -c '"$1" analyze --motion y-sine --cycles 0.5 --gnuplot "" --out "$2" > /dev/full' _ "$master" "$work/analyze"
expect master_ik_stdout 6 "writing standard output failed: No space left on device" \
  bash -c 'echo "{\"pose\":[0,0,0.8,0,0,0]}" | "$1" kinematics ik > /dev/full' _ "$master"

# The DBC generator.
expect dbc_output_devfull 6 "writing /dev/full (--output) $enospc" "$dbc" --output /dev/full
expect dbc_stdout 6 "writing standard output failed: No space left on device" bash -c '"$1" > /dev/full' _ "$dbc"

# The PKI tool: a site's folder on a full file system.
fresh_tmpfs
head -c 1M /dev/zero > "$full/filler" 2> /dev/null
expect pki_full 6 "teleop-pki: error: writing under $full/site failed" \
  bash "$src/deploy/security/teleop-pki.sh" --dir "$full/site" init

# The spy against a slave that publishes its vehicle state: echo to a full standard output
# stops at once, a recording on a full file system ends with exit 6 naming it.
start slave_dds "$slave" --sim --dds --domain "$spy_domain" --scenario "$scenario" --duration 20 --priority 0
expect spy_echo_stdout 6 "writing standard output failed: No space left on device" \
  bash -c '"$1" --domain "$2" echo vehicle_state --duration 10 --timeout 8 > /dev/full' _ "$spy" "$spy_domain"
fresh_tmpfs
expect spy_record_tmpfs 6 "writing $full/drive.mcap (the recording) $enospc" \
  "$spy" --domain "$spy_domain" record "$full/drive.mcap" --duration 10 --compression none
kill "$slave_dds_pid" 2> /dev/null
wait "$slave_dds_pid" 2> /dev/null
echo "PASS: every output's failure named its file and ended with the documented status"
