#!/bin/bash
# Runs inside user-mode Linux as the link between the two hosts of two_hosts_test.sh (netem
# mode): the guest's vec0 and vec1 are raw sockets on the host-side veth ends, bridged here
# with `tc netem` on both egresses, so each direction gets the delay and the loss once.
#   netem_router.sh READY_FILE STOP_FILE NETEM_ARGS...
# Writes READY_FILE once the bridge forwards, then waits (bounded by run-in-uml.sh's timeout)
# for STOP_FILE and prints what netem did.
set -u
ready=$1 stop=$2
shift 2
set -e
ip link add br0 type bridge forward_delay 0 stp_state 0
for dev in vec0 vec1; do
  ip link set "$dev" master br0
  ip link set "$dev" up
  tc qdisc add dev "$dev" root netem "$@"
done
ip link set br0 up
set +e
echo ready > "$ready"
while [[ ! -e $stop ]]; do sleep 0.2; done
for dev in vec0 vec1; do
  echo "netem on $dev: $(tc -s qdisc show dev "$dev" | tr -s ' \n' ' ')"
  echo "$dev: $(ip -s link show dev "$dev" | tr -s ' \n' ' ')"
done
