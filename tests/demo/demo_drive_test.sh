#!/usr/bin/env bash
# deploy/demo-drive.sh into a temporary run folder on a DDS domain from the allocator
# (tests/support/dds_domains.sh; loopback profile), then:
# both summaries parse and carry their keys, the vehicle drove and stopped, the platform
# parked, and the run folder holds the CSV logs and the plots.
# Usage: demo_drive_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1 build=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
# shellcheck source=../support/dds_domains.sh
source "$(dirname "$0")/../support/dds_domains.sh"
teleop_reserve_dds_domain domain
command -v jq > /dev/null || fail "jq is not installed (deploy/install-deps.sh)"
run=$(mktemp -d)
trap 'rm -rf "$run"' EXIT

status=0
"$src/deploy/demo-drive.sh" "$build" "$run" "$src/deploy/scenarios/demo.yaml" "$domain" \
  > "$run/demo.out" 2>&1 || status=$?
cat "$run/demo.out"
[[ $status -eq 0 ]] || fail "demo-drive.sh exited $status"

for file in slave.csv slave_summary.json vehicle_speed_and_controls.png vehicle_path.png \
            master/platform.csv master/master_summary.json master/cue_and_pose.png \
            master/leg_lengths.png master/tracking_error.png; do
  [[ -s $run/$file ]] || fail "the run folder lacks $file"
done
slave=$run/slave_summary.json master=$run/master/master_summary.json
jq -e . "$slave" > /dev/null || fail "slave_summary.json does not parse"
jq -e . "$master" > /dev/null || fail "master_summary.json does not parse"
for key in distance_m top_speed_mps stops operator_to_vehicle_latency rejected_commands \
           latched_faults final_mode; do
  jq -e "has(\"$key\")" "$slave" > /dev/null || fail "slave_summary.json lacks $key"
done
for key in tracking_error_rms_mm cue_age_ms vehicle_states_received end_reason latched_faults \
           parked_at_end loop; do
  jq -e "has(\"$key\")" "$master" > /dev/null || fail "master_summary.json lacks $key"
done
# The vehicle drove (the scripted operator's commands reached it) and stopped at least once
# (the van or, on a stalled host, link loss); the operator's commands arrived with latencies.
jq -e '.distance_m > 10 and (.stops | length) >= 1' "$slave" > /dev/null ||
  fail "the vehicle did not drive and stop: $(jq -c '{distance_m, stops}' "$slave")"
jq -e '.operator_to_vehicle_latency.to_can_command_frame.samples > 1000' "$slave" > /dev/null ||
  fail "too few commands reached the vehicle"
# The master got the vehicle's states and parked at the end.
jq -e '.vehicle_states_received > 1000 and .parked_at_end == true' "$master" > /dev/null ||
  fail "the master did not follow the vehicle and park: $(jq -c . "$master")"
grep -q "== Summary of the drive" "$run/demo.out" || fail "no closing summary printed"
echo "PASS: demo drive, stops: $(jq -c '[.stops[].cause]' "$slave")"
