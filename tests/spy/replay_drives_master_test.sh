#!/usr/bin/env bash
# A master driven by a recorded vehicle: the simulated slave and a master drive are recorded
# (the vehicle's topics only), then the recording is replayed to a master with no slave; that
# master must receive the vehicle state and turn it into motion cues. Loopback, on a domain
# from the allocator (tests/support/dds_domains.sh).
#   replay_drives_master_test.sh BUILD_DIR SCENARIO RUN_DIR
set -euo pipefail
bin="$1" scenario="$2" run="$3"
# shellcheck source=../support/dds_domains.sh
source "$(dirname "$0")/../support/dds_domains.sh"
teleop_reserve_dds_domain domain
rm -rf "$run"
mkdir -p "$run"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$bin/slave/teleop-slave" --sim --dds --domain "$domain" --scenario "$scenario" --duration 10 \
  > "$run/slave.log" 2>&1 &
slave=$!
"$bin/spy/teleop-spy" --domain "$domain" record "$run/vehicle.mcap" \
  --topics vehicle_state,ranges,health --duration 9 > "$run/record.log" 2>&1 &
recorder=$!
"$bin/master/teleop-master" drive --engage --domain "$domain" --driver-scenario "$scenario" --duration 8 \
  --control-socket "$run/master.sock" \
  --out "$run/live" > "$run/live.log" 2>&1 || [[ $? -eq 4 ]] || fail "the live master: $(cat "$run/live.log")"
wait "$recorder" || fail "the recorder: $(cat "$run/record.log")"
wait "$slave" || true
cat "$run/record.log"

"$bin/master/teleop-master" drive --engage --domain "$domain" --driver-scenario "$scenario" --duration 8 \
  --control-socket "$run/master.sock" \
  --out "$run/replayed" > "$run/replayed.log" 2>&1 &
master=$!
"$bin/spy/teleop-spy" --domain "$domain" --wait 10 replay "$run/vehicle.mcap" > "$run/replay.log" 2>&1 ||
  fail "the replay: $(cat "$run/replay.log")"
wait "$master" || [[ $? -eq 4 ]] || fail "the replayed master: $(cat "$run/replayed.log")"
cat "$run/replay.log"

summary="$run/replayed/master_summary.json"
[[ -s $summary ]] || fail "no $summary"
received=$(jq '.vehicle_states_received' "$summary")
cue_s=$(jq '.cue_active_s' "$summary")
echo "live master: $(jq -c '{vehicle_states_received, cue_active_s}' "$run/live/master_summary.json")"
echo "replayed master: $(jq -c '{vehicle_states_received, cue_active_s, cue_age_ms}' "$summary")"
[[ $received -gt 50 ]] || fail "the master took $received vehicle states from the replay"
awk -v s="$cue_s" 'BEGIN { exit !(s > 0.5) }' || fail "the master cued for $cue_s s only"
echo "PASS"
