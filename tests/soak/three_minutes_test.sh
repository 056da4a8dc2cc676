#!/bin/bash
# soak.three_minutes: deploy/soak.sh 3 in a fresh run folder, removed when the soak passes and
# kept (its path printed) when it fails.
#   three_minutes_test.sh SOURCE_DIR BUILD_DIR
# On a DDS domain from the allocator (tests/support/dds_domains.sh), not the soak's default.
set -u
source_dir=$1 build_dir=$2
# shellcheck source=../support/dds_domains.sh
source "$(dirname "$0")/../support/dds_domains.sh"
teleop_reserve_dds_domain domain || exit 1
run=$(mktemp -d "${TMPDIR:-/tmp}/teleop-soak.XXXXXX")
TELEOP_SOAK_OUT=$run TELEOP_SOAK_DOMAIN=$domain "$source_dir/deploy/soak.sh" 3 "$build_dir"
status=$?
if [[ $status -eq 0 ]]; then
  rm -rf "$run"
else
  echo "soak failed (exit $status); run folder kept: $run"
fi
exit "$status"
