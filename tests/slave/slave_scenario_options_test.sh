#!/bin/bash
# teleop-slave's --scenario is required except for a real vehicle (--can IFACE --dds): each
# command line below either fails naming why, or gets past the scenario check to the CAN
# interface (which does not exist on this host, so no DDS participant is ever created).
#
#   slave_scenario_options_test.sh TELEOP_SLAVE SCENARIO
set -u
slave=$1
scenario=$2
out=$(mktemp -d "${TMPDIR:-/tmp}/teleop-slave-options.XXXXXX")
trap 'rm -rf "$out"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect NAME STATUS TEXT [ARGS...]: the slave run with ARGS exits STATUS and its output
# contains TEXT.
expect() {
  local name=$1 want_status=$2 text=$3
  shift 3
  timeout 20 "$slave" --priority 0 "$@" > "$out/$name.log" 2>&1
  local status=$?
  if [[ $status != "$want_status" ]]; then
    fail "$name: exit status $status, expected $want_status"
    cat "$out/$name.log"
  elif ! grep -qF -- "$text" "$out/$name.log"; then
    fail "$name: no \"$text\" in the output:"
    cat "$out/$name.log"
  else
    echo "ok: $name (exit $status: $(grep -F -- "$text" "$out/$name.log" | head -n 1))"
  fi
}

# CLI11's exit statuses for a missing required option and a failed check.
required=106
invalid=105
expect scripted_needs_scenario $required "--scenario is required without --dds"
expect sim_needs_scenario $required "--scenario is required without --dds" --sim
expect dds_sim_needs_scenario $required "--scenario is required with --sim" --dds
expect link_loss_needs_scenario $required "--link-loss-at needs --scenario" \
  --can teleop-none0 --dds --link-loss-at 3
# A real vehicle: past the scenario check, the missing interface is the (setup) error, exit 2.
expect real_vehicle_needs_no_scenario 2 "teleop-none0" --can teleop-none0 --dds
if grep -qF -- "--scenario" "$out/real_vehicle_needs_no_scenario.log"; then
  fail "real_vehicle_needs_no_scenario: still asks for a scenario"
fi
# A scenario still works with --can --dds, and a missing scenario file is a clear error.
expect scenario_file_checked $invalid "no_such_scenario.yaml" --sim --scenario no_such_scenario.yaml
expect scenario_with_real_vehicle 2 "teleop-none0" --can teleop-none0 --dds --scenario "$scenario"

[[ $failures == 0 ]] || exit 1
