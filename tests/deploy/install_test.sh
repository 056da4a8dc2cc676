#!/bin/bash
# `cmake --install` of the build tree into a DESTDIR: the FHS layout under the prefix, the
# installed binaries reading the installed configuration and DDS profiles (never the source
# tree, which is still on this machine), the systemd units (their required keys;
# systemd-analyze verify where it is installed) and the CAN bring-up script. A site's edits
# surviving an upgrade are dpkg's conffile handling (tests/deploy/package_test.sh). Creates no
# DDS participant: every DDS check fails at the profile.
#
#   install_test.sh SOURCE_DIR BUILD_DIR PREFIX BINDIR SBINDIR CONFIG_DIR UNIT_DIR SYSUSERS_DIR DATADIR
# (the last six as this build installs them; relative ones are under PREFIX).
set -u
source_dir=$1 build=$2 prefix=$3
shift 3
under() { [[ $1 == /* ]] && echo "$1" || echo "$prefix/$1"; }
bin=$(under "$1") sbin=$(under "$2") config=$(under "$3") units=$(under "$4")
sysusers=$(under "$5") data=$(under "$6")/teleop
dest=$(mktemp -d "${TMPDIR:-/tmp}/teleop-install.XXXXXX")
trap 'rm -rf "$dest"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }
# Nothing may point the binaries at other files.
unset TELEOP_CONFIG_DIR TELEOP_DDS_DIR

DESTDIR=$dest cmake --install "$build" > "$dest.log" 2>&1 ||
  { cat "$dest.log"; rm -f "$dest.log"; echo "FAIL: cmake --install failed (is everything built?)"; exit 1; }
rm -f "$dest.log"
root=$dest

# The layout.
for f in "$bin/teleop-master" "$bin/teleop-slave" "$bin/teleop-spy" "$bin/teleop-vehicle-sim" \
  "$bin/teleop-estop" "$sbin/teleop-can-up"; do
  [[ -x $root$f ]] || fail "$f is not installed as an executable"
done
for f in "$config/platform.yaml" "$config/hardware.yaml" "$config/potentiometers_iio.yaml" \
  "$config/slave.yaml" "$config/vehicle.yaml" \
  "$config/operator.yaml" "$config/master.env" "$config/slave.env" \
  "$config/dds/teleop_profiles.xml" "$units/teleop-master.service" \
  "$units/teleop-slave@.service" "$units/teleop-can@.service" \
  "$units/teleop-discovery-server.service" "$sysusers/teleop.conf" "$sbin/teleop-pki" \
  "$data/scenarios/slave_drive.yaml" "$data/scenarios/demo.yaml" "$data/can/vehicle.dbc"; do
  [[ -f $root$f ]] || fail "$f is not installed"
done
[[ -d $root$config/security && $(stat -c %a "$root$config/security") == 750 ]] ||
  fail "$config/security is not installed as a folder of mode 0750"
[[ -z $(ls -A "$root$config/security") ]] || fail "the install put files into $config/security"
ok "layout under $prefix: $(cd "$root" && find . -type f | wc -l) files"

# The installed master reads the installed platform.yaml: it works from / with no override,
# and a key added to the installed copy is the error, naming that file.
out=$(cd / && "$root$bin/teleop-master" kinematics workspace 2>&1)
grep -q '"axes"' <<< "$out" || fail "installed teleop-master kinematics workspace: $out"
cp "$root$config/platform.yaml" "$dest/platform.yaml"
echo "installed_copy_probe: 1" >> "$root$config/platform.yaml"
out=$(cd / && "$root$bin/teleop-master" kinematics workspace 2>&1)
status=$?
[[ $status == 2 && $out == *"$root$config/platform.yaml"*"installed_copy_probe: unknown key"* ]] ||
  fail "teleop-master did not read the installed platform.yaml (exit $status): $out"
cp "$dest/platform.yaml" "$root$config/platform.yaml"
ok "teleop-master reads $config/platform.yaml"
# With the source tree (and the build tree in it) hidden under an empty tmpfs in a mount
# namespace of its own, where that is permitted (root).
if unshare --mount bash -c 'mount -t tmpfs none "$1"' _ "$source_dir" 2> /dev/null; then
  out=$(unshare --mount bash -c 'mount -t tmpfs none "$1" && cd / && "$2" kinematics workspace' \
    _ "$source_dir" "$root$bin/teleop-master" 2>&1)
  grep -q '"axes"' <<< "$out" || fail "installed teleop-master without the source tree: $out"
  ok "teleop-master runs with $source_dir hidden"
else
  echo "note: a mount namespace with a tmpfs is not permitted here; the source tree stayed visible"
fi

# The installed slave reads the installed slave.yaml, vehicle.yaml and DDS profiles (an unknown
# profile fails before any participant exists, naming the installed profiles file).
out=$(cd / && timeout 20 "$root$bin/teleop-slave" --sim --dds --profile no-such-profile \
  --scenario "$root$data/scenarios/slave_drive.yaml" --priority 0 --duration 1 2>&1)
status=$?
[[ $status == 2 && $out == *"$root$config/dds/teleop_profiles.xml"* ]] ||
  fail "teleop-slave did not use the installed profiles (exit $status): $out"
echo "installed_copy_probe: 1" >> "$root$config/slave.yaml"
out=$(cd / && timeout 20 "$root$bin/teleop-slave" --can can0 --dds --priority 0 2>&1)
status=$?
[[ $status == 2 && $out == *"$root$config/slave.yaml"*"installed_copy_probe"* ]] ||
  fail "teleop-slave did not read the installed slave.yaml (exit $status): $out"
ok "teleop-slave reads $config/slave.yaml and $config/dds/teleop_profiles.xml"
out=$(cd / && timeout 20 "$root$bin/teleop-spy" --profile no-such-profile participants 2>&1)
[[ $out == *"$root$config/dds/teleop_profiles.xml"* ]] ||
  fail "teleop-spy did not use the installed profiles: $out"
ok "teleop-spy reads $config/dds/teleop_profiles.xml"

# The units: what a deployment relies on.
# need UNIT LINE...: UNIT has each LINE exactly.
need() {
  local unit=$1
  shift
  for line in "$@"; do
    grep -qxF -- "$line" "$root$units/$unit" || fail "$unit: no line '$line'"
  done
}
need teleop-master.service "Restart=on-failure" "RestartPreventExitStatus=1 2 3" "User=teleop" "LimitRTPRIO=90" \
  "LimitMEMLOCK=infinity" "KillSignal=SIGTERM" "TimeoutStopSec=45s" \
  "EnvironmentFile=-$config/master.env" "StartLimitBurst=3" "WantedBy=multi-user.target"
need teleop-slave@.service "Restart=on-failure" "RestartPreventExitStatus=2" "User=teleop" "LimitRTPRIO=90" \
  "LimitMEMLOCK=infinity" "KillSignal=SIGTERM" "TimeoutStopSec=10s" \
  "BindsTo=teleop-can@%i.service" "EnvironmentFile=-$config/slave.env" "StartLimitBurst=3"
grep -qE "^After=.*teleop-can@%i\.service" "$root$units/teleop-slave@.service" ||
  fail "teleop-slave@.service is not ordered after teleop-can@%i.service"
need teleop-can@.service "Type=oneshot" "RemainAfterExit=yes" \
  "BindsTo=sys-subsystem-net-devices-%i.device" "After=sys-subsystem-net-devices-%i.device" \
  "ExecStart=$sbin/teleop-can-up \$TELEOP_CAN_OPTIONS %i" "ExecStop=$sbin/teleop-can-up --down %i"
need teleop-master.service "Environment=TELEOP_SECURITY_DIR=$config/security/master TELEOP_DDS_PARTITION=vehicle_1"
need teleop-slave@.service "Environment=TELEOP_SECURITY_DIR=$config/security/slave TELEOP_DDS_PARTITION=vehicle_1"
grep -q "^Environment=TELEOP_DDS_PROFILE=lan " "$root$units/teleop-master.service" ||
  fail "teleop-master.service does not default to the secured lan profile"
grep -q "^ExecStartPre=.*WARNING: runs WITHOUT DDS Security" "$root$units/teleop-discovery-server.service" ||
  fail "teleop-discovery-server.service does not warn that it runs without security"
need teleop-discovery-server.service "Restart=on-failure" "User=teleop" \
  "ExecStart=/usr/bin/fast-discovery-server -x discovery-server-insecure@$config/dds/teleop_profiles.xml"
grep -q 'profile_name="discovery-server-insecure"' "$root$config/dds/teleop_profiles.xml" ||
  fail "the installed profiles file has no discovery-server-insecure profile"
grep -qE "^ExecStart=$bin/teleop-master drive " "$root$units/teleop-master.service" ||
  fail "teleop-master.service does not run $bin/teleop-master drive"
! grep -qE "^ExecStart=.* --engage( |$)" "$root$units/teleop-master.service" ||
  fail "teleop-master.service engages the platform at start (--engage): only the operator may"
grep -qE "^ExecStart=$bin/teleop-slave --can %i --dds " "$root$units/teleop-slave@.service" ||
  fail "teleop-slave@.service does not run $bin/teleop-slave --can %i --dds"
ok "the units have their restart policy, real-time limits, user, stop and dependencies"

# systemd's own check, on copies whose absolute paths point into the DESTDIR (verify checks
# that every ExecStart program exists); any message is a failure.
if command -v systemd-analyze > /dev/null; then
  mkdir -p "$dest/verify"
  for unit in teleop-master.service teleop-slave@.service teleop-can@.service \
    teleop-discovery-server.service; do
    sed "s|=$prefix/|=$root$prefix/|; s|=-$prefix/|=-$root$prefix/|" "$root$units/$unit" > "$dest/verify/$unit"
  done
  cp "$dest/verify/teleop-slave@.service" "$dest/verify/teleop-slave@can0.service"
  cp "$dest/verify/teleop-can@.service" "$dest/verify/teleop-can@can0.service"
  out=$(cd "$dest/verify" && systemd-analyze verify teleop-master.service \
    teleop-slave@can0.service teleop-can@can0.service teleop-discovery-server.service 2>&1)
  status=$?
  [[ $status == 0 && -z $out ]] || fail "systemd-analyze verify (exit $status): $out"
  ok "systemd-analyze verify: no complaint"
else
  echo "note: systemd-analyze is not installed; the units were checked for their keys only"
fi

# The CAN bring-up script, installed: its usage (the behaviour is tests/deploy/can_up_test.sh).
out=$("$root$sbin/teleop-can-up" --help 2>&1)
[[ $? == 0 && $out == *"usage:"* ]] || fail "teleop-can-up --help: $out"
# The installed scripts name the release, as the binaries do.
version=$("$root$bin/teleop-master" --version | sed 's/^teleop-master //')
for script in teleop-can-up teleop-pki; do
  out=$("$root$sbin/$script" --version 2>&1)
  [[ $out == "$script $version" ]] || fail "$script --version: '$out', not '$script $version'"
done
ok "the installed scripts' --version: $version"

[[ $failures == 0 ]] || exit 1
