#!/bin/bash
# can-up.sh: brings up the vehicle's CAN interface for teleop-slave (installed as
# teleop-can-up; the teleop-can@IFACE.service unit runs it before the slave).
#
#   can-up.sh [--bitrate B] [--restart-ms R] [--txqueuelen N] IFACE    a real CAN interface
#   can-up.sh --vcan IFACE                                            a virtual one (vcan)
#   can-up.sh --down IFACE                                            takes IFACE down
#
# A real interface is configured with exactly
#   ip link set IFACE down
#   ip link set IFACE type can bitrate B restart-ms R
#   ip link set IFACE txqueuelen N
#   ip link set IFACE up
# (defaults: 500000 bit/s, the vehicle bus of deploy/can/vehicle.dbc; restart-ms 100, so that
# the controller leaves bus-off by itself after 100 ms; txqueuelen 32, about 100 ms of the
# slave's own traffic: a longer queue would send stale actuator commands after a stall).
# When IFACE is already up with these settings nothing is changed, so running it again is
# harmless. With --vcan the interface is created when missing and set up (vcan has no bitrate
# and no queue). --down of a missing interface is not an error (an unplugged adapter).
# Prints the resulting state (ip -details -statistics link show).
#
# Exit status: 0 up; 1 an ip command failed or IFACE is not up afterwards; 2 bad usage;
# 3 no such interface; 4 IFACE is not a CAN interface of the requested kind.
set -u

prog=can-up.sh
# The installed copy names its release here (deploy/CMakeLists.txt writes it).
version="source tree"
bitrate=500000
restart_ms=100
txqueuelen=32
mode=can
iface=
bus_options=

usage() {  # [STATUS]: 2 (bad usage, on stderr) unless told otherwise
  local status=${1:-2}
  {
    echo "usage: $prog [--bitrate B] [--restart-ms R] [--txqueuelen N] IFACE"
    echo "       $prog --vcan IFACE"
    echo "       $prog --down IFACE"
  } >&$((status == 0 ? 1 : 2))
  exit "$status"
}
die() {
  local status=$1
  shift
  echo "$prog: error: $*" >&2
  exit "$status"
}
# need_uint NAME VALUE MIN MAX: VALUE is a decimal integer in [MIN, MAX].
need_uint() {
  if ! [[ $2 =~ ^[0-9]{1,9}$ ]] || ((10#$2 < $3 || 10#$2 > $4)); then
    die 2 "$1 must be an integer in [$3, $4], not '$2'"
  fi
}

while [[ $# -gt 0 ]]; do
  case $1 in
    --bitrate) [[ $# -ge 2 ]] || usage; bitrate=$2; bus_options+=" $1"; shift 2 ;;
    --restart-ms) [[ $# -ge 2 ]] || usage; restart_ms=$2; bus_options+=" $1"; shift 2 ;;
    --txqueuelen) [[ $# -ge 2 ]] || usage; txqueuelen=$2; bus_options+=" $1"; shift 2 ;;
    --vcan) mode=vcan; shift ;;
    --down) mode=down; shift ;;
    -h | --help) usage 0 ;;
    --version) echo "teleop-can-up $version"; exit 0 ;;
    -*) echo "$prog: unknown option $1" >&2; usage ;;
    *) [[ -z $iface ]] || usage; iface=$1; shift ;;
  esac
done
[[ -n $iface ]] || usage
[[ $mode == can || -z $bus_options ]] || die 2 "--$mode takes no${bus_options} (a vcan has no bitrate and no queue)"
# Classic CAN tops out at 1 Mbit/s; restart-ms 0 turns automatic bus-off recovery off.
need_uint --bitrate "$bitrate" 1 1000000
need_uint --restart-ms "$restart_ms" 0 60000
need_uint --txqueuelen "$txqueuelen" 1 100000
command -v ip > /dev/null || die 1 "ip (Debian package iproute2) not found"

# run CMD...: one ip command, echoed; its failure ends the script with status 1.
run() {
  echo "+ $*"
  "$@" || die 1 "'$*' failed"
}

# The details of IFACE, or nothing when it does not exist.
details() { ip -details link show dev "$iface" 2> /dev/null; }

# The kind of an existing interface from its details: can (a real controller), vcan, vxcan,
# can-other (a CAN device ip cannot configure, e.g. slcan) or not-can:LINKTYPE.
kind_of() {
  local text=$1 link
  link=$(awk '$1 ~ /^link\// { sub("link/", "", $1); print $1; exit }' <<< "$text")
  if [[ $link != can ]]; then
    echo "not-can:${link:-unknown}"
  elif grep -qE '^[[:space:]]+can[[:space:]]' <<< "$text"; then
    echo can
  elif grep -qE '^[[:space:]]+vcan([[:space:]]|$)' <<< "$text"; then
    echo vcan
  elif grep -qE '^[[:space:]]+vxcan([[:space:]]|$)' <<< "$text"; then
    echo vxcan
  else
    echo can-other
  fi
}

# field TEXT WORD: the token after the first WORD in TEXT ("" when absent).
field() {
  awk -v word="$2" '{ for (i = 1; i < NF; ++i) if ($i == word) { print $(i + 1); exit } }' <<< "$1"
}
is_up() { head -n 1 <<< "$1" | grep -qE '<([^>]*,)?UP(,[^>]*)?>'; }

show_state() {
  local text
  text=$(ip -details -statistics link show dev "$iface") || die 1 "cannot read the state of $iface"
  echo "$text"
  is_up "$text" || die 1 "$iface is not up"
  local state
  state=$(field "$text" state)
  if [[ $(kind_of "$text") == can ]]; then
    # The controller's state, on the line of the kind "can" (maybe with control-mode flags
    # before it): ERROR-ACTIVE on a healthy bus.
    state=$(awk '$1 == "can" { for (i = 2; i < NF; ++i) if ($i == "state") { print $(i + 1); exit } }' <<< "$text")
    case $state in
      BUS-OFF | STOPPED)
        echo "$prog: warning: $iface is up but its controller is $state (bus wired and terminated? peers powered?)" >&2 ;;
    esac
  fi
  echo "$prog: $iface is up${state:+ ($state)}"
}

text=$(details)
if [[ -z $text ]]; then
  case $mode in
    vcan)
      # The vcan module may not be loaded yet; where it is built in or loaded, this is a no-op.
      if command -v modprobe > /dev/null; then modprobe vcan 2> /dev/null || true; fi
      run ip link add dev "$iface" type vcan
      text=$(details)
      [[ -n $text ]] || die 1 "$iface was created but does not show"
      ;;
    down)
      echo "$prog: no interface '$iface': nothing to take down"
      exit 0
      ;;
    *)
      die 3 "no network interface '$iface' (is the CAN adapter plugged in and its driver loaded? 'ip link show' lists the interfaces; a virtual one needs --vcan)"
      ;;
  esac
fi

kind=$(kind_of "$text")
case $mode:$kind in
  down:can | down:vcan | down:vxcan | down:can-other)
    run ip link set "$iface" down
    echo "$prog: $iface is down"
    exit 0
    ;;
  can:can | vcan:vcan) ;;
  can:vcan | can:vxcan)
    die 4 "'$iface' is a virtual CAN interface ($kind): it has no bitrate; use --vcan" ;;
  vcan:can)
    die 4 "'$iface' is a real CAN interface: drop --vcan (its bitrate must be set)" ;;
  *:can-other)
    die 4 "'$iface' is a CAN device that ip cannot configure (slcan? set its bitrate with slcand)" ;;
  *)
    die 4 "'$iface' is not a CAN interface (link type ${kind#not-can:})" ;;
esac

if [[ $mode == can ]]; then
  # Nothing to do when it is already up as asked: a second run does not interrupt the bus.
  if is_up "$text" && [[ $(field "$text" bitrate) == "$bitrate" &&
    $(field "$text" restart-ms) == "$restart_ms" && $(field "$text" qlen) == "$txqueuelen" ]]; then
    echo "$prog: $iface is already up at $bitrate bit/s, restart-ms $restart_ms, txqueuelen $txqueuelen"
  else
    run ip link set "$iface" down
    run ip link set "$iface" type can bitrate "$bitrate" restart-ms "$restart_ms"
    run ip link set "$iface" txqueuelen "$txqueuelen"
    run ip link set "$iface" up
  fi
elif is_up "$text"; then
  echo "$prog: $iface is already up"
else
  run ip link set "$iface" up
fi
show_state
