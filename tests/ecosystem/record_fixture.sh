#!/usr/bin/env bash
# Records a short run for check_mcap.mjs: test publishers of every topic (two keys on one of
# them), two recorders (zstd, all topics; lz4, vehicle state) and teleop-spy echo of the same
# run, all on the loopback profile, on a DDS domain from the allocator.
#   record_fixture.sh SPY PUBLISHER RUN_DIR
set -euo pipefail
spy="$1" publisher="$2" run_dir="$3"
# shellcheck source=../support/dds_domains.sh
source "$(dirname "$0")/../support/dds_domains.sh"
teleop_reserve_dds_domain domain
rm -rf "$run_dir"
mkdir -p "$run_dir"
pids=()
trap 'kill "${pids[@]}" 2>/dev/null || true; wait 2>/dev/null || true' EXIT

publish() {
  "$publisher" --domain "$domain" "$@" >/dev/null &
  pids+=($!)
}
publish --topic vehicle_state --rate 100 --key 4
publish --topic vehicle_state --rate 50 --key 5
publish --topic ranges --rate 50 --key 4
publish --topic emergency_stop --rate 5 --key 4
publish --topic health --rate 2 --key 4
publish --topic driver_controls --rate 20 --key 4
publish --topic platform_state --rate 20 --key 4

"$spy" --domain "$domain" record "$run_dir/all-zstd.mcap" --duration 5 &
recorders=($!)
"$spy" --domain "$domain" record "$run_dir/vehicle-lz4.mcap" --duration 5 --compression lz4 \
  --topics vehicle_state &
recorders+=($!)
# Echo starts after the recorders and stops well before them: its samples are recorded too.
"$spy" --domain "$domain" echo vehicle_state --json --key 4 --count 50 --timeout 10 \
  > "$run_dir/echo-vehicle_state.jsonl"
"$spy" --domain "$domain" echo ranges --json --count 20 --timeout 10 > "$run_dir/echo-ranges.jsonl"
for pid in "${recorders[@]}"; do wait "$pid"; done
ls -l "$run_dir"

# A damaged copy, which the check must refuse: one byte in the middle of the data section.
damaged="$run_dir-damaged"
rm -rf "$damaged"
mkdir -p "$damaged"
cp "$run_dir/all-zstd.mcap" "$run_dir"/echo-*.jsonl "$damaged/"
size=$(stat -c %s "$damaged/all-zstd.mcap")
printf '\xa5' | dd of="$damaged/all-zstd.mcap" bs=1 seek=$((size / 2)) conv=notrunc status=none
