#!/bin/bash
# DDS Security between two "hosts" (network namespaces joined by a veth pair, both ends inside
# namespaces), with the secured lan profile and a site PKI made by deploy/security/teleop-pki.sh
# in the test's temporary folder.
#   TELEOP_SPY=teleop-spy security_test.sh MODE TELEOP_MASTER TELEOP_SLAVE SCENARIO
# MODE:
#   wire       the same drive unsecured (lan-insecure) and secured, each captured on the
#              master's end of the veth: the unsecured capture shows the participant names,
#              their host, user and process, the type names and the operator's throttle; the
#              secured one shows none of them, and the topic names only inside the permissions
#              documents that
#              the authentication handshake carries in the clear (DDS Security's design). The
#              secured vehicle drives, and the spy with its identity reads its state.
#   intruders  a secured vehicle 1 and vehicle 2; from the master's host: a master without
#              credentials, one with an identity of another CA, one with the spy's identity
#              (no writer, so no driver_controls either: a startup error), the simulator of vehicle 1 aimed
#              at vehicle 2 (in vehicle 2's partition: refused at startup; in its own: no
#              match). None of them moves a vehicle; the spy without credentials or of the
#              other CA sees no participant. Then the real master drives vehicle 1, and
#              vehicle 2 still stands.
# Exit status: 0 pass, 1 fail, 77 skip (not root, no namespaces).
set -u
mode=$1 master=$2 slave=$3 scenario=$4
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
teleop_reserve_dds_domain domain || exit 1
spy=${TELEOP_SPY:-}
[[ -x $spy ]] || fail "TELEOP_SPY does not name the teleop-spy executable"
pki_tool=$here/../../deploy/security/teleop-pki.sh

[[ $(id -u) -eq 0 ]] || { echo "SKIP: needs root for ip netns"; exit 77; }
m=teleop_sm_$$ v=teleop_sv_$$
master_ip=192.168.42.10 vehicle_ip=192.168.42.20
ip netns add "$m" 2> /dev/null || { echo "SKIP: ip netns add failed: no network namespaces"; exit 77; }
ip netns add "$v" || fail "ip netns add $v"
trap 'status=$?; for ns in "$m" "$v"; do ip netns del "$ns" 2> /dev/null; done; (exit $status); cleanup' EXIT
for ns in "$m" "$v"; do
  [[ ! -d /proc/sys/net/ipv6 ]] || ip netns exec "$ns" sysctl -q -w net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1 ||
    fail "sysctl in $ns"
  ip -n "$ns" link set lo up || fail "lo up in $ns"
done
ip -n "$m" link add vm type veth peer name vv netns "$v" || fail "veth pair"
ip -n "$m" addr add "$master_ip/24" dev vm && ip -n "$m" link set vm up || fail "vm up"
ip -n "$v" addr add "$vehicle_ip/24" dev vv && ip -n "$v" link set vv up || fail "vv up"
for _ in $(seq 1 200); do
  [[ $(ip netns exec "$m" cat /sys/class/net/vm/operstate) == up &&
     $(ip netns exec "$v" cat /sys/class/net/vv/operstate) == up ]] && break
  sleep 0.05
done

# The site (vehicles 1 and 2, a simulator for each) and an intruder's look-alike site: same
# names and roles, another CA.
pki=$work/pki other=$work/other-pki
"$pki_tool" --dir "$pki" init --domain "$domain" > "$work/pki.log" 2>&1 || { cat "$work/pki.log"; fail "teleop-pki init"; }
"$pki_tool" --dir "$pki" add vehicle_2 --role slave --vehicle 2 >> "$work/pki.log" 2>&1 || fail "teleop-pki add vehicle_2"
"$pki_tool" --dir "$other" init --domain "$domain" > "$work/other-pki.log" 2>&1 || fail "teleop-pki init (other CA)"

master_lan=(--profile lan --interface "$master_ip" --peer "$vehicle_ip")
slave_lan=(--profile lan --interface "$vehicle_ip" --peer "$master_ip")

# slave NAME IDENTITY_DIR VEHICLE_ID [PROFILE]: a simulated vehicle on the vehicle's host.
start_slave() {
  local name=$1 identity=$2 id=$3 profile=${4:-lan}
  start "$name" env TELEOP_SECURITY_DIR="$identity" TELEOP_DDS_PARTITION="vehicle_$id" \
    ip netns exec "$v" "$slave" --sim --dds --domain "$domain" --profile "$profile" \
    --interface "$vehicle_ip" --peer "$master_ip" --vehicle-id "$id" --scenario "$scenario" \
    --duration 120 --priority 0 --log "$work/$name.csv"
  # Its first line, once its participant, readers and writers exist.
  wait_for_text "$work/$name.log" " Hz" 20 || fail "$name did not start: $(tail -n 5 "$work/$name.log")"
}
# master NAME IDENTITY_DIR PARTITION VEHICLE_ID SECONDS [PROFILE]: the scripted operator.
start_master() {
  local name=$1 identity=$2 partition=$3 id=$4 seconds=$5 profile=${6:-lan}
  start "$name" env TELEOP_SECURITY_DIR="$identity" TELEOP_DDS_PARTITION="$partition" \
    ip netns exec "$m" "$master" drive --engage --domain "$domain" --profile "$profile" \
    --interface "$master_ip" --peer "$vehicle_ip" --vehicle-id "$id" \
    --driver-scenario "$scenario" --duration "$seconds" --out "$work/$name" \
    --park-after-vehicle-loss 30
}
# spy IDENTITY_DIR PROFILE ARGS...: teleop-spy on the master's host.
run_spy() {
  local identity=$1 profile=$2
  shift 2
  env TELEOP_SECURITY_DIR="$identity" ip netns exec "$m" timeout 30 "$spy" --domain "$domain" \
    --profile "$profile" --interface "$master_ip" --peer "$vehicle_ip" --peer "$master_ip" "$@"
}
# anonymous FILE: every participant of the vehicle's host in the spy's list FILE is secured
# and shows no name and no topic (the intruders on the master's host have their own).
anonymous() {
  awk -v ip="$vehicle_ip" '
    /^[^ ]/ { head = $0; vehicle = 0; next }
    /^  locators:/ && index($0, ip ":") { vehicle = 1; n++; if (head !~ /^\(DDS Security/) bad = 1 }
    vehicle && /^  (writes|reads):./ { bad = 1 }
    END { exit !(n > 0 && !bad) }' "$1"
}
# never_drove NAME: the slave NAME never left standby and its speed stayed at zero.
never_drove() {
  local log=$work/$1.log csv=$work/$1.csv
  ! grep -q "mode driving" "$log" || fail "$1 started driving: $(grep -m1 "mode driving" "$log")"
  local speed
  speed=$(csv_column "$csv" speed_mps)
  awk -F, -v s="$speed" 'NR > 1 && $s > m { m = $s } END { printf "  top speed %.3f m/s\n", m; exit !(m <= 0.05) }' "$csv" ||
    fail "$1 moved"
}
# wait_master NAME SECONDS: waits for master NAME (started for SECONDS) to end, bounded.
wait_master() {
  wait_exit "$(eval echo "\$${1}_pid")" "$(($2 + 40))"
  echo "  $1 ended with status $exit_status"
}

case $mode in
  wire)
    # capture_run NAME PROFILE: one drive of about 8 s with a capture of the master's veth end.
    capture_run() {
      local name=$1 profile=$2
      start "cap_$name" ip netns exec "$m" python3 "$here/capture.py" vm "$work/$name.pcap" \
        "$work/$name.stop" 120
      wait_for_text "$work/cap_$name.log" capturing 10 || fail "the capture did not start"
      start_slave "slave_$name" "$pki/slave" 1 "$profile"
      start_master "master_$name" "$pki/master" vehicle_1 1 60 "$profile"
      wait_for_text "$work/slave_$name.log" "mode driving" 30 || fail "the $name vehicle never drove"
      if [[ $name == secured ]]; then
        # The spy's identity reads the state of the secured vehicle.
        run_spy "$pki/spy" lan --partition '*' echo vehicle_state --count 3 --timeout 10 \
          > "$work/spy_secured.txt" 2>&1 || fail "the spy did not read the secured vehicle: $(cat "$work/spy_secured.txt")"
        grep -q "speed_mps" "$work/spy_secured.txt" || fail "the spy's echo has no vehicle state"
        echo "the spy with its identity read $(grep -c "speed_mps" "$work/spy_secured.txt") vehicle states"
        run_spy "$pki/spy" lan --wait 3 participants > "$work/spy_participants.txt" 2>&1 ||
          fail "the spy with its identity listed no participant: $(cat "$work/spy_participants.txt")"
        grep -q "CN=master" "$work/spy_participants.txt" && grep -q "CN=slave" "$work/spy_participants.txt" ||
          fail "the spy does not show the master's and the slave's certificates: $(cat "$work/spy_participants.txt")"
        grep -q "teleop/driver_controls" "$work/spy_participants.txt" ||
          fail "the spy with its identity does not see the driver_controls endpoints"
        echo "the spy with its identity lists: $(grep -o "CN=[a-z_]*" "$work/spy_participants.txt" | sort -u | tr '\n' ' ')"
      fi
      sleep 6  # the span of driving that the capture records
      stop_cleanly "$(eval echo "\$master_${name}_pid")" 40 "teleop-master ($name)"
      stop_cleanly "$(eval echo "\$slave_${name}_pid")" 10 "teleop-slave ($name)"
      touch "$work/$name.stop"
      wait_exit "$(eval echo "\$cap_${name}_pid")" 10
      grep "captured" "$work/cap_$name.log"
    }
    capture_run plain lan-insecure
    grep -q "WITHOUT DDS Security" "$work/master_plain.log" || fail "lan-insecure did not warn"
    capture_run secured lan
    # count FILE TEXT: occurrences of TEXT in FILE's bytes.
    count() { grep -a -o -F -- "$2" "$1" | wc -l; }
    # The scenario's throttle, 0.3, as the IEEE double that driver_controls carries.
    throttle() { python3 -c 'import struct, sys; print(open(sys.argv[1], "rb").read().count(struct.pack("<d", 0.3)))' "$1"; }
    # What the unsecured link shows: the participants' names, host, user and process, the
    # topic and type names, and the throttle the operator holds.
    strings=(teleop-master teleop-slave fastdds.physical_data teleop::msg::DriverControls
      teleop::msg::VehicleState)
    for text in "${strings[@]}" teleop/driver_controls teleop/vehicle_state; do
      plain=$(count "$work/plain.pcap" "$text")
      echo "  \"$text\": $plain times unsecured"
      ((plain > 0)) || fail "the unsecured capture does not show \"$text\": the check would prove nothing"
    done
    plain=$(throttle "$work/plain.pcap")
    echo "  throttle 0.3: $plain times unsecured"
    ((plain > 0)) || fail "the unsecured capture does not show the throttle"
    failed=0
    for text in "${strings[@]}"; do
      n=$(count "$work/secured.pcap" "$text")
      echo "  \"$text\": $n times secured"
      ((n == 0)) || failed=1
    done
    n=$(throttle "$work/secured.pcap")
    echo "  throttle 0.3: $n times secured"
    ((n == 0)) || failed=1
    for topic in driver_controls vehicle_state; do
      all=$(count "$work/secured.pcap" "teleop/$topic")
      in_permissions=$(count "$work/secured.pcap" "<topic>teleop/$topic</topic>")
      echo "  \"teleop/$topic\": $all times secured, $in_permissions of them in a permissions document"
      ((all == in_permissions)) || failed=1
    done
    ((failed == 0)) || fail "the secured capture shows plain text that the unsecured one shows"
    ;;
  intruders)
    start_slave slave1 "$pki/slave" 1
    start_slave slave2 "$pki/vehicle_2" 2
    echo "no credentials:"
    start_master nocreds "$pki/master" vehicle_1 1 8 lan-insecure
    # It gets the secured participants' announcements (plain text by DDS Security's design),
    # and nothing else: no name, no topic, no sample, and it says why.
    run_spy "$pki/spy" lan-insecure --wait 3 participants > "$work/spy_nocreds.txt" 2> "$work/spy_nocreds.err"
    cat "$work/spy_nocreds.txt" "$work/spy_nocreds.err"
    # (The certificate subjects, /O=teleop/CN=ROLE, are in the announcements by design.)
    anonymous "$work/spy_nocreds.txt" || fail "the spy without credentials sees names or topics of the vehicles"
    grep -q "has no DDS Security credentials" "$work/spy_nocreds.err" ||
      fail "the spy without credentials did not say why it sees nothing"
    run_spy "$pki/spy" lan-insecure --wait 1 echo vehicle_state --timeout 4 > "$work/spy_nocreds_echo.txt" 2>&1
    spy_status=$?
    [[ $spy_status -eq 3 ]] || fail "the spy without credentials read vehicle_state (status $spy_status): $(head -c 300 "$work/spy_nocreds_echo.txt")"
    grep -q "has no DDS Security credentials" "$work/spy_nocreds_echo.txt" || fail "the echo without credentials did not say why"
    echo "  the spy without credentials read no vehicle state: $(grep -m1 "no sample" "$work/spy_nocreds_echo.txt")"
    wait_master nocreds 8
    echo "an identity of another CA:"
    start_master otherca "$other/master" vehicle_1 1 8
    run_spy "$other/spy" lan --wait 3 participants > "$work/spy_otherca.txt" 2> "$work/spy_otherca.err"
    cat "$work/spy_otherca.txt" "$work/spy_otherca.err"
    anonymous "$work/spy_otherca.txt" || fail "the spy of another CA sees names or topics of the vehicles"
    grep -q "failed DDS Security authentication" "$work/spy_otherca.err" ||
      fail "the spy of another CA did not say that authentication failed"
    run_spy "$other/spy" lan --wait 1 --partition '*' echo vehicle_state --timeout 4 > "$work/spy_otherca_echo.txt" 2>&1
    spy_status=$?
    [[ $spy_status -eq 3 ]] || fail "the spy of another CA read vehicle_state (status $spy_status)"
    echo "  the spy of another CA read no vehicle state"
    wait_master otherca 8
    echo "the spy's identity as a master:"
    start_master asspy "$pki/spy" vehicle_1 1 8
    wait_master asspy 8
    [[ $exit_status -eq 2 ]] || fail "a master with the spy's identity did not fail at startup"
    # Its first writer is refused (platform_state, before driver_controls), naming the identity.
    grep -q "cannot create the DDS writer of teleop/.*permissions of $pki/spy" "$work/asspy.log" ||
      fail "the spy identity's refusal does not name the writer and the identity: $(tail -n 3 "$work/asspy.log")"
    grep "DDS writer" "$work/asspy.log" | head -n 1
    echo "the simulator of vehicle 1 in vehicle 2's partition:"
    start_master to2 "$pki/master" vehicle_2 2 8
    wait_master to2 8
    [[ $exit_status -eq 2 ]] || fail "vehicle 1's simulator was let into vehicle 2's partition"
    grep "DDS" "$work/to2.log" | head -n 1
    echo "the simulator of vehicle 1 commanding vehicle 2 from its own partition:"
    start_master as2 "$pki/master" vehicle_1 2 8
    wait_master as2 8
    echo "vehicle 1 and vehicle 2 after the intruders:"
    never_drove slave1
    never_drove slave2
    echo "the site's master drives vehicle 1:"
    start_master master1 "$pki/master" vehicle_1 1 60
    wait_for_text "$work/slave1.log" "mode driving" 30 || fail "the site's own master did not drive vehicle 1"
    sleep 4  # vehicle 2 has that long to (wrongly) follow vehicle 1's commands
    stop_cleanly "$master1_pid" 40 "teleop-master (vehicle 1)"
    echo "vehicle 2 while vehicle 1 drove:"
    never_drove slave2
    stop_cleanly "$slave1_pid" 10 "teleop-slave (vehicle 1)"
    stop_cleanly "$slave2_pid" 10 "teleop-slave (vehicle 2)"
    ;;
  *) fail "unknown mode $mode" ;;
esac
echo "PASS"
