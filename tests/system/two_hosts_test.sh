#!/bin/bash
# The master and the slave on two "hosts": network namespaces joined by a veth pair (both ends
# inside namespaces, nothing on this machine's own network), DDS over UDP on that link only
# (the lan and discovery-client profiles have no shared memory, which ignores namespaces),
# with DDS Security: a site PKI made by deploy/security/teleop-pki.sh in the test's temporary
# folder, each process with its role's identity, in vehicle 1's partition.
#   two_hosts_test.sh MODE TELEOP_MASTER TELEOP_SLAVE SCENARIO
# MODE:
#   loss       nftables drops 10 % of the UDP datagrams leaving each host: the vehicle keeps
#              driving (no link-loss stop) and the platform keeps getting its cues.
#   netem      the same with `tc netem delay 30ms loss 10%` each way, in a user-mode Linux
#              guest that bridges the two hosts (this machine's kernel has no netem); the
#              slave's link-loss and command-age bounds are 0.5 s there (see below).
#   cut        the link goes down (ip link set down) for 3 s while driving: the vehicle stops
#              within its bound, nothing hangs, and when the link is back the slave stays
#              stopped, through the operator's open throttle, until the operator re-arms.
#              Multicast is dropped on both hosts: secured discovery by initial peers alone,
#              the way a site without multicast (or without a discovery server) runs.
#   discovery  discovery through a Fast DDS discovery server on the master's host (multicast
#              dropped on both hosts) instead of initial peers; without DDS Security (the
#              -insecure profiles: Fast DDS 2.9.1 has no secure discovery server, and
#              refuses the secured discovery-client profile).
# Exit status: 0 pass, 1 fail, 77 skip (not root, no namespaces, no user-mode Linux).
set -u
mode=$1 master=$2 slave=$3 scenario=$4
source "$(dirname "$0")/lib.sh"
teleop_reserve_dds_domain domain || exit 1

[[ $(id -u) -eq 0 ]] || { echo "SKIP: needs root for ip netns"; exit 77; }
m=teleop_m_$$ v=teleop_v_$$ r=teleop_r_$$
master_ip=192.168.42.10 vehicle_ip=192.168.42.20  # the addresses the lan profile names
ip netns add "$m" 2> /dev/null || { echo "SKIP: ip netns add failed: no network namespaces"; exit 77; }
ip netns add "$v" || fail "ip netns add $v"
stop_file=$work/router.stop
remove_namespaces() {
  touch "$stop_file"  # a user-mode Linux router ends by itself, printing what netem did
  if [[ -n ${router_pid:-} ]] && kill -0 "$router_pid" 2> /dev/null; then
    wait_exit "$router_pid" 30
  fi
  for ns in "$m" "$v" "$r"; do ip netns del "$ns" 2> /dev/null; done
}
trap 'status=$?; remove_namespaces; (exit $status); cleanup' EXIT
for ns in "$m" "$v"; do
  [[ ! -d /proc/sys/net/ipv6 ]] || ip netns exec "$ns" sysctl -q -w net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1 ||
    fail "sysctl in $ns"
  ip -n "$ns" link set lo up || fail "lo up in $ns"
done
if [[ $mode == netem ]]; then
  # This machine's kernel has no netem: the link runs through user-mode Linux, whose kernel
  # has it. A third namespace holds the two host-side veth ends; the guest, started in it,
  # attaches to them as vec0 and vec1 (raw sockets) and bridges them through netem. The
  # master and the slave themselves run here at full speed. A packet socket also receives
  # what it sends, which the guest's bridge would take for frames from the other side: a
  # classic BPF filter on the guest's sockets drops those (skb pkt_type PACKET_OUTGOING).
  ip netns add "$r" || fail "ip netns add $r"
  ip -n "$m" link add vm type veth peer name ra netns "$r" || fail "veth pair vm-ra"
  ip -n "$v" link add vv type veth peer name rb netns "$r" || fail "veth pair vv-rb"
  for dev in ra rb; do ip -n "$r" link set "$dev" up || fail "$dev up"; done
  # struct sock_filter[4], little endian: ld pkttype; jeq OUTGOING (4); ret 0; ret 65535.
  printf '\x20\x00\x00\x00\x04\xf0\xff\xff\x15\x00\x00\x01\x04\x00\x00\x00' > "$work/no-outgoing.bpf"
  printf '\x06\x00\x00\x00\x00\x00\x00\x00\x06\x00\x00\x00\xff\xff\x00\x00' >> "$work/no-outgoing.bpf"
  uml_dir=$(cd "$(dirname "$0")/../uml" && pwd)
  start router ip netns exec "$r" bash "$uml_dir/run-in-uml.sh" --vcan 0 \
    --module lib/crc-ccitt.ko --module net/ipv6/ipv6.ko --module net/llc/llc.ko \
    --module net/802/stp.ko --module net/bridge/bridge.ko --module net/sched/sch_netem.ko \
    --kernel-arg "vec0:transport=raw,ifname=ra,bpffile=$work/no-outgoing.bpf" \
    --kernel-arg "vec1:transport=raw,ifname=rb,bpffile=$work/no-outgoing.bpf" \
    --timeout 300 -- bash "$(cd "$(dirname "$0")" && pwd)/netem_router.sh" \
    "$work/router.ready" "$stop_file" delay 30ms loss 10%
  deadline=$((SECONDS + 60))
  while [[ ! -e $work/router.ready ]] && ((SECONDS < deadline)); do
    if ! kill -0 "$router_pid" 2> /dev/null; then
      wait "$router_pid"
      router_status=$?
      cat "$work/router.log"
      [[ $router_status -eq 77 ]] && exit 77
      fail "the user-mode Linux router ended before it was ready"
    fi
    sleep 0.1
  done
  [[ -e $work/router.ready ]] || fail "the user-mode Linux router was not ready within 60 s"
else
  ip -n "$m" link add vm type veth peer name vv netns "$v" || fail "veth pair"
fi
ip -n "$m" addr add "$master_ip/24" dev vm && ip -n "$m" link set vm up || fail "vm up"
ip -n "$v" addr add "$vehicle_ip/24" dev vv && ip -n "$v" link set vv up || fail "vv up"
# A participant made before its interface is operationally up finds no usable interface.
for _ in $(seq 1 200); do
  [[ $(ip netns exec "$m" cat /sys/class/net/vm/operstate) == up &&
     $(ip netns exec "$v" cat /sys/class/net/vv/operstate) == up ]] && break
  sleep 0.05
done
if [[ $mode == netem ]]; then
  # The guest that forwards is one slow virtual CPU beside other tests: it may stall for
  # seconds after it says it is ready. Up to ten rounds of three pings (about 25 s at most).
  : > "$work/ping.log"
  pinged=false
  for _ in $(seq 1 10); do
    if ip netns exec "$m" ping -c 3 -i 0.2 -W 2 "$vehicle_ip" >> "$work/ping.log" 2>&1; then
      pinged=true
      break
    fi
  done
  $pinged || fail "no ping through the router: $(cat "$work/ping.log")"
  echo "through the router: $(grep rtt "$work/ping.log" | tail -n 1)"
fi

# nft_drop NS DEV RULE...: a counting drop rule on NS's output through DEV.
nft_drop() {
  local ns=$1 dev=$2
  shift 2
  ip netns exec "$ns" nft add table inet teleop_test 2> /dev/null
  ip netns exec "$ns" nft add chain inet teleop_test out '{ type filter hook output priority 0; }' 2> /dev/null
  ip netns exec "$ns" nft add rule inet teleop_test out oifname "$dev" "$@" counter drop ||
    fail "nft rule in $ns: $*"
}
drop_multicast() {  # on both hosts' links
  nft_drop "$m" vm ip daddr 224.0.0.0/4
  nft_drop "$v" vv ip daddr 224.0.0.0/4
}
nft_dropped() {  # packets dropped by NS's rules
  ip netns exec "$1" nft list table inet teleop_test 2> /dev/null |
    awk '/counter packets/ { for (i = 1; i < NF; i++) if ($i == "packets") n += $(i + 1) } END { print n + 0 }'
}

"$(dirname "$0")/../../deploy/security/teleop-pki.sh" --dir "$work/pki" init --domain "$domain" \
  > "$work/pki.log" 2>&1 || fail "teleop-pki init: $(cat "$work/pki.log")"
export TELEOP_DDS_PARTITION=vehicle_1
master_dds=(--profile lan --interface "$master_ip" --peer "$vehicle_ip")
slave_dds=(--profile lan --interface "$vehicle_ip" --peer "$master_ip")
park_after=2
slave_config=()
case $mode in
  loss)
    nft_drop "$m" vm meta l4proto udp numgen random mod 100 '<' 10
    nft_drop "$v" vv meta l4proto udp numgen random mod 100 '<' 10
    ;;
  netem)
    # The guest forwarding the frames stalls now and then on this shared machine (up to a few
    # hundred ms seen), which the slave's 0.1 s link-loss and command-age bounds take for a
    # lost link; the network's own 30 ms and 10 % would need 7 samples lost in a row. Here
    # the bounds are 0.5 s: the test shows DDS through real delay and loss, the loss test
    # the bounds themselves.
    sed -E -e 's/^(  link_loss_timeout_s:) 0\.100( |$)/\1 0.5  \2/' \
      -e 's/^(  max_command_age_s:) 0\.100( |$)/\1 0.5  \2/' \
      "$(dirname "$0")/../../deploy/config/slave.yaml" > "$work/slave.yaml"
    [[ $(grep -cE "^  (link_loss_timeout_s|max_command_age_s): 0\.5 " "$work/slave.yaml") == 2 ]] ||
      fail "slave.yaml no longer has the expected lines"
    slave_config=(--config "$work/slave.yaml")
    ;;
  cut)
    park_after=20  # the master waits out the cut instead of parking
    drop_multicast
    ;;
  discovery)
    command -v fast-discovery-server > /dev/null ||
      fail "fast-discovery-server (package fastdds-tools) not found"
    drop_multicast
    # The server on the master's host, from the shipped profile (on the LAN transport),
    # without DDS Security: Fast DDS 2.9.1 has no secure discovery server (docs/security.md).
    profiles=$(cd "$(dirname "$0")/../../deploy/dds" && pwd)/teleop_profiles.xml
    start server ip netns exec "$m" stdbuf -oL fast-discovery-server -x "discovery-server-insecure@$profiles"
    wait_for_text "$work/server.log" "Server is running" 10 || fail "the discovery server did not start"
    master_dds=(--profile discovery-client-insecure --interface "$master_ip" --discovery-server "$master_ip:11811")
    slave_dds=(--profile discovery-client-insecure --interface "$vehicle_ip" --discovery-server "$master_ip:11811")
    ;;
  *) fail "unknown mode $mode" ;;
esac

start slave env TELEOP_SECURITY_DIR="$work/pki/slave" ip netns exec "$v" "$slave" "${slave_config[@]}" --sim --dds --domain "$domain" "${slave_dds[@]}" \
  --scenario "$scenario" --duration 60 --priority 0 --log "$work/slave.csv"
start master env TELEOP_SECURITY_DIR="$work/pki/master" ip netns exec "$m" "$master" drive --engage --domain "$domain" "${master_dds[@]}" \
  --driver-scenario "$scenario" --duration 60 --out "$work/master" \
  --park-after-vehicle-loss "$park_after"
wait_for_text "$work/slave.log" "mode driving" 60 || fail "the slave never started driving"
armed_t=$(grep -m1 "mode driving" "$work/slave.log" | sed -E 's/^t=([0-9.]+) s.*/\1/')
echo "armed at slave time $armed_t s"

if [[ $mode == cut ]]; then
  sleep 3
  cut_at=$(now_s)
  ip -n "$v" link set vv down || fail "cut"
  wait_for_text "$work/slave.log" "stop cause link_loss" 10 || fail "the slave did not notice the cut"
  awk -v a="$cut_at" -v b="$(now_s)" 'BEGIN { d = b - a
    printf "link down -> link-loss stop seen: %.3f s\n", d; exit !(d <= 1.1) }' ||
    fail "the link loss took longer than 0.1 s + 1 s of margin to notice"
  sleep 3
  ip -n "$v" link set vv up || fail "restore"
  echo "link up again; the operator re-arms at scenario time 14 s"
  # Past the re-arm at 14 s and a few seconds of driving after it.
  rearm_t=$(awk -v a="$armed_t" 'BEGIN { print a + 13.5 }')
  deadline=$((SECONDS + 40))
  while ((SECONDS < deadline)); do
    last_t=$(tail -n 1 "$work/slave.csv" | cut -d, -f1)
    awk -v l="$last_t" -v r="$rearm_t" 'BEGIN { exit !(l > r + 4) }' && break
    sleep 0.1
  done
else
  sleep 10
fi

# The window the checks look at ends here: stopping the master ends the operator's commands,
# which the slave then rightly takes for a link loss.
window_end_t=$(tail -n 1 "$work/slave.csv" | cut -d, -f1)
if [[ $mode == cut ]]; then
  # The cut made the vehicle stop for link loss, which the operator did not command: the
  # master says so with exit 4.
  kill -TERM "$master_pid"
  wait_exit "$master_pid" 40
  [[ $exit_status -eq 4 ]] || fail "teleop-master drive exited with $exit_status after the cut, not 4"
  tail -n 1 "$work/master.log" | grep -q "^drive: exit 4: the vehicle stopped for link_loss" ||
    fail "the master's last line does not name the link loss: $(tail -n 1 "$work/master.log")"
else
  stop_cleanly "$master_pid" 40 "teleop-master drive"
fi
stop_cleanly "$slave_pid" 10 teleop-slave
case $mode in
  loss) echo "nftables dropped $(nft_dropped "$m") datagrams leaving the master's host, $(nft_dropped "$v") leaving the vehicle's" ;;
  cut)
    # Both sides did announce themselves by multicast, and none of it passed: what matched
    # them was the initial peers.
    multicast=$(($(nft_dropped "$m") + $(nft_dropped "$v")))
    echo "nftables dropped $multicast multicast datagrams; discovery was by initial peers alone"
    ((multicast > 0)) || fail "no multicast was sent: the run does not show discovery without it"
    ;;
  netem)
    touch "$stop_file"
    wait_exit "$router_pid" 30
    grep "^netem on" "$work/router.log"
    ;;
esac

t_col=$(csv_column "$work/slave.csv" t_s)
cause_col=$(csv_column "$work/slave.csv" stop_cause)
speed_col=$(csv_column "$work/slave.csv" speed_mps)
if [[ $mode == cut ]]; then
  check_stop "$work/slave.csv" link_loss "$rearm_t" > "$work/stop.txt"
  stop_status=$?
  cat "$work/stop.txt"
  [[ $stop_status -eq 0 ]] || fail "the vehicle did not stop, or drove before the re-arm"
  grep -q "driving again" "$work/stop.txt" || fail "the slave did not drive again after the re-arm"
else
  # No link-loss stop while the master ran, and driving at the end of that window.
  awk -F, -v t="$t_col" -v c="$cause_col" -v s="$speed_col" -v end="$window_end_t" '
    NR == 1 || $t + 0 > end + 0 { next }
    $c == "link_loss" && lost == "" { lost = $t }
    { v = $s }
    END {
      if (lost != "") { printf "FAIL: a link-loss stop at t=%s s\n", lost; exit 1 }
      printf "no link-loss stop in %.1f s; vehicle speed at the end: %.2f m/s\n", end, v
      exit !(v > 0.5) }' "$work/slave.csv" || fail "the vehicle did not keep driving"
fi
# The cues kept coming: the share of the engaged ticks after the first cue that had a fresh one.
mode_col=$(csv_column "$work/master/platform.csv" mode)
fresh_col=$(csv_column "$work/master/platform.csv" cue_fresh)
[[ -n $fresh_col && -n $mode_col ]] || fail "platform.csv has no mode or cue_fresh column"
awk -F, -v f="$fresh_col" -v m="$mode_col" -v need="$([[ $mode == cut ]] && echo 0.5 || echo 0.9)" '
  NR == 1 { next }
  $f == 1 { started = 1 }
  started && $m == "engaged" { n++; fresh += ($f == 1) }
  END { share = n ? fresh / n : 0
        printf "cue fresh on %.1f %% of %d engaged ticks since the first cue\n", 100 * share, n
        exit !(share >= need) }' "$work/master/platform.csv" || fail "the cues did not keep coming"
echo "PASS"
