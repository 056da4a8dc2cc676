#!/bin/bash
# Master and slave as separate processes on loopback DDS: the operator's commands reach the
# vehicle's actuators; SIGKILL of the master makes the slave stop the vehicle within its
# link-loss time (slave.yaml: 0.1 s) plus the controlled stop, and it stays stopped.
#   kill_master_test.sh TELEOP_MASTER TELEOP_SLAVE SCENARIO
set -u
master=$1 slave=$2 scenario=$3
source "$(dirname "$0")/lib.sh"
teleop_reserve_dds_domain domain || exit 1

start slave "$slave" --sim --dds --domain "$domain" --scenario "$scenario" --duration 60 \
  --priority 0 --log "$work/slave.csv"
start master "$master" drive --engage --domain "$domain" --driver-scenario "$scenario" --duration 60
# The master homes and engages its platform (a few seconds), then its operator arms the
# vehicle and drives off.
wait_for_text "$work/slave.log" "mode driving" 40 || fail "the slave never started driving"
sleep 3
speed_col=$(csv_column "$work/slave.csv" speed_mps)
throttle_col=$(csv_column "$work/slave.csv" DriveCommand.accelerator)
moving=$(tail -n 1 "$work/slave.csv" | cut -d, -f"$speed_col")
throttle=$(tail -n 1 "$work/slave.csv" | cut -d, -f"$throttle_col")
echo "before the kill: speed $moving m/s, accelerator command $throttle"
awk -v v="$moving" -v a="$throttle" 'BEGIN { exit !(v > 0.3 && a > 0.05) }' ||
  fail "the operator's throttle did not reach the vehicle (speed $moving, accelerator $throttle)"

killed_at=$(now_s)
kill -9 "$master_pid"; wait "$master_pid" 2> /dev/null
wait_for_text "$work/slave.log" "stop cause link_loss" 10 ||
  fail "the slave did not notice the master's death"
noticed_at=$(now_s)
awk -v a="$killed_at" -v b="$noticed_at" 'BEGIN {
  d = b - a; printf "SIGKILL -> link-loss stop seen: %.3f s (link-loss time 0.100 s + log and poll delays)\n", d
  exit !(d <= 1.1) }' || fail "the link loss took longer than 0.1 s + 1 s of margin to notice"

sleep 4  # the stop, then standing still with nobody commanding
stop_cleanly "$slave_pid" 10 teleop-slave
check_stop "$work/slave.csv" link_loss || fail "the vehicle did not stop safely"
grep -q "end .*mode=stopping stop_cause=link_loss" "$work/slave.log" ||
  fail "the slave did not end stopped for the link loss: $(grep 'end t=' "$work/slave.log")"
echo "PASS"
