#!/usr/bin/env bash
# teleop-view against real DDS publishers on loopback, checked by Node tests (node --test) of
# spy/view/web/test/: the protocol with @foxglove/ws-protocol and hostile clients, or the page
# in headless Chromium (playwright-core) during a scripted drive of teleop-master and
# teleop-slave.
# or, on a domain secured by DDS Security (a site made by teleop-pki.sh, on 127.0.0.1), the view
# with the spy's identity reading a publisher with the slave's.
# Usage: view_test.sh protocol|page|secured SOURCE_DIR BUILD_DIR WS_PORT HTTP_PORT OUT_DIR
set -euo pipefail
mode=$1 src=$2 build=$3 ws_port=$4 http_port=$5 out=$6
# shellcheck source=../../system/lib.sh
source "$src/tests/system/lib.sh"
teleop_reserve_dds_domain domain
web=$src/spy/view/web
[[ -d $web/node_modules/@foxglove/ws-protocol ]] ||
  fail "the npm packages of $web are missing: run deploy/install-deps.sh (npm ci there)"
mkdir -p "$out"

view_args=(--domain "$domain" --port "$ws_port" --http "$http_port")
if [[ $mode == protocol ]]; then
  publisher=$build/tests/dds/teleop_dds_test_publisher
  # platform_state at 1 kHz: a client that never reads fills its queue within seconds.
  for spec in vehicle_state:100 platform_state:1000 driver_controls:50 ranges:20 health:5 \
              emergency_stop:5; do
    start "pub_${spec%%:*}" "$publisher" --topic "${spec%%:*}" --domain "$domain" \
      --rate "${spec##*:}"
  done
  view_args+=(--client-queue-bytes 65536)
  test_file=protocol.test.mjs
elif [[ $mode == secured ]]; then
  bash "$src/deploy/security/teleop-pki.sh" --dir "$work/site" init --domain "$domain" \
    > "$work/pki.log" 2>&1 || fail "teleop-pki.sh init failed"
  secured=(--profile lan --interface 127.0.0.1 --peer 127.0.0.1)
  TELEOP_SECURITY_DIR=$work/site/slave TELEOP_DDS_PARTITION=vehicle_1 \
    start pub_vehicle_state "$build/tests/dds/teleop_dds_test_publisher" --topic vehicle_state \
    --domain "$domain" --rate 50 "${secured[@]}"
  view_args+=("${secured[@]}" --security-dir "$work/site/spy" --partition '*')
  test_file=secured.test.mjs
else
  scenario=$src/deploy/scenarios/demo.yaml
  test_file=page.test.mjs
fi
start view "$build/spy/view/teleop-view" "${view_args[@]}"
wait_for_text "$work/view.log" "page on http" 20 || fail "teleop-view did not start"

export TELEOP_VIEW_WS=ws://127.0.0.1:$ws_port TELEOP_VIEW_HTTP=http://127.0.0.1:$http_port/
export TELEOP_VIEW_PID=$view_pid TELEOP_DOMAIN=$domain TELEOP_OUT_DIR=$out
export TELEOP_SPY=$build/spy/teleop-spy
# The page test asks for the drive to start (once the browser shows the page) and to stop
# (to see the page notice that the data stopped) by creating these files.
export TELEOP_DRIVE_GO=$work/go TELEOP_DRIVE_STOP=$work/stop
(cd "$web" && exec node --test --test-force-exit --test-reporter=spec "test/$test_file") &
node_pid=$!
started_pids+=("$node_pid")
driving=no
while kill -0 "$node_pid" 2> /dev/null; do
  if [[ $mode == page && $driving == no && -e $TELEOP_DRIVE_GO ]]; then
    # The master homes its platform first, then plays the scenario as the operator.
    start slave "$build/slave/teleop-slave" --sim --dds --domain "$domain" \
      --scenario "$scenario" --duration 60
    start master "$build/master/teleop-master" drive --engage --domain "$domain" \
      --driver-scenario "$scenario" --duration 40 --out "$work/master"
    driving=yes
  fi
  if [[ $driving == yes && -e $TELEOP_DRIVE_STOP ]]; then
    kill -9 "$slave_pid" "$master_pid" 2> /dev/null || true
    wait "$slave_pid" "$master_pid" 2> /dev/null || true
    # The shared cleanup kills what is in started_pids under set -e: only the living.
    alive=()
    for pid in "${started_pids[@]}"; do
      [[ $pid == "$slave_pid" || $pid == "$master_pid" ]] || alive+=("$pid")
    done
    started_pids=("${alive[@]}")
    driving=stopped
  fi
  sleep 0.05
done
status=0
wait "$node_pid" || status=$?
# It has ended: the shared cleanup (set -e) kills only the living.
alive=()
for pid in "${started_pids[@]}"; do [[ $pid == "$node_pid" ]] || alive+=("$pid"); done
started_pids=("${alive[@]}")
exit "$status"
