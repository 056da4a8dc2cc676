#!/bin/bash
# A stand-in for iproute2's `ip`, for testing deploy/can/can-up.sh without CAN hardware.
# Installed as `ip` early on PATH by can_up_test.sh. Every call is appended to
# $FAKE_IP_DIR/calls; interfaces are files $FAKE_IP_DIR/IFACE.{kind,up,bitrate,restart,qlen}
# (kind: can, vcan, ether, slcan). Answers `[-details] [-statistics] link show dev IFACE` in
# the format of iproute2 6.1, and changes the state on `link set` and `link add ... type vcan`.
# A call whose text matches the regular expression $FAKE_IP_FAIL fails with status 2.
set -u
dir=${FAKE_IP_DIR:?}
echo "ip $*" >> "$dir/calls"
if [[ -n ${FAKE_IP_FAIL:-} && "ip $*" =~ $FAKE_IP_FAIL ]]; then
  echo "RTNETLINK answers: Operation not permitted" >&2
  exit 2
fi
get() { cat "$dir/$1.$2" 2> /dev/null; }
put() { echo "$3" > "$dir/$1.$2"; }

show() {
  local i=$1 kind up bitrate restart qlen flags
  kind=$(get "$i" kind) up=$(get "$i" up) bitrate=$(get "$i" bitrate)
  restart=$(get "$i" restart) qlen=$(get "$i" qlen)
  case $kind in
    can | slcan)
      flags=NOARP,ECHO
      [[ $up == 1 ]] && flags=NOARP,UP,LOWER_UP,ECHO
      echo "3: $i: <$flags> mtu 16 qdisc pfifo_fast state $([[ $up == 1 ]] && echo UP || echo DOWN) mode DEFAULT group default qlen ${qlen:-10}"
      echo "    link/can  promiscuity 0 minmtu 0 maxmtu 0 "
      if [[ $kind == can ]]; then
        echo "    can state $([[ $up == 1 ]] && echo ERROR-ACTIVE || echo STOPPED) (berr-counter tx 0 rx 0) restart-ms ${restart:-0} "
        [[ -n $bitrate ]] && printf '\t  bitrate %s sample-point 0.875 \n' "$bitrate"
        printf '\t  mcp251x: tseg1 3..16 tseg2 2..8 sjw 1..4 brp 1..64 brp-inc 1\n'
        printf '\t  clock 8000000 numtxqueues 1 numrxqueues 1 gso_max_size 65536 gso_max_segs 65535 \n'
      else
        echo "    addrgenmode none numtxqueues 1 numrxqueues 1 gso_max_size 65536 gso_max_segs 65535 "
      fi
      ;;
    vcan)
      flags=NOARP
      [[ $up == 1 ]] && flags=NOARP,UP,LOWER_UP
      echo "5: $i: <$flags> mtu 72 qdisc noqueue state $([[ $up == 1 ]] && echo UNKNOWN || echo DOWN) mode DEFAULT group default qlen 1000"
      echo "    link/can  promiscuity 0 minmtu 0 maxmtu 0 "
      echo "    vcan numtxqueues 1 numrxqueues 1 gso_max_size 65536 gso_max_segs 65535 "
      ;;
    ether)
      echo "2: $i: <BROADCAST,MULTICAST,UP,LOWER_UP> mtu 1500 qdisc fq_codel state UP mode DEFAULT group default qlen 1000"
      echo "    link/ether 52:54:00:12:34:56 brd ff:ff:ff:ff:ff:ff promiscuity 0 minmtu 68 maxmtu 65535 "
      ;;
  esac
  if [[ ${statistics:-0} == 1 ]]; then
    echo "    RX:  bytes packets errors dropped  missed   mcast"
    echo "             0       0      0       0       0       0"
  fi
}

statistics=0
while [[ ${1:-} == -* ]]; do
  [[ $1 == -statistics || $1 == -s ]] && statistics=1
  shift
done
case "$*" in
  "link show dev "*)
    iface=$4
    if [[ ! -f $dir/$iface.kind ]]; then
      echo "Device \"$iface\" does not exist." >&2
      exit 1
    fi
    show "$iface"
    ;;
  "link add dev "*" type vcan")
    put "$4" kind vcan
    put "$4" up 0
    ;;
  "link set "*)
    iface=$3
    [[ -f $dir/$iface.kind ]] || { echo "Cannot find device \"$iface\"" >&2; exit 1; }
    shift 3
    while [[ $# -gt 0 ]]; do
      case $1 in
        up) put "$iface" up 1; shift ;;
        down) put "$iface" up 0; shift ;;
        type)
          # As the kernel: the bit timing of a running controller cannot change.
          if [[ $(get "$iface" up) == 1 ]]; then
            echo "RTNETLINK answers: Device or resource busy" >&2
            exit 2
          fi
          shift 2 ;;
        bitrate) put "$iface" bitrate "$2"; shift 2 ;;
        restart-ms) put "$iface" restart "$2"; shift 2 ;;
        txqueuelen) put "$iface" qlen "$2"; shift 2 ;;
        *) echo "fake ip: unexpected '$1'" >&2; exit 1 ;;
      esac
    done
    ;;
  *) echo "fake ip: unexpected command 'ip $*'" >&2; exit 1 ;;
esac
