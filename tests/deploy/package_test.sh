#!/usr/bin/env bash
# The Debian packages (cmake/TeleopPackaging.cmake), built with CPack from this build tree:
# together they hold exactly what `cmake --install` installs, each file in one package; every
# file of the configuration folder is a conffile; the dependencies are named. As root, dpkg
# installs them into a scratch root: the postinst makes the teleop user and the credentials
# folder; an upgrade keeps a site's edited configuration (dpkg's .dpkg-dist beside it) and
# updates an unedited one.
# usage: package_test.sh BUILD_DIR CONFIG_DIR(absolute, as installed) VERSION
set -uo pipefail
build=$1 config_dir=$2 version=$3
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }

cpack --config "$build/CPackConfig.cmake" -B "$work/packages" > "$work/cpack.log" 2>&1 ||
  { cat "$work/cpack.log"; echo "FAIL: cpack"; exit 1; }
packages=()
for name in common master slave; do
  deb=$(ls "$work"/packages/teleop-${name}_"$version"_*.deb 2>/dev/null)
  [[ -f $deb ]] || { fail "no teleop-$name package"; continue; }
  packages+=("$deb")
done
((${#packages[@]} == 3)) || { echo "$failures failure(s)"; exit 1; }

# Contents: the union is the installed tree, with no file in two packages.
DESTDIR="$work/installed" cmake --install "$build" > /dev/null || fail "cmake --install"
(cd "$work/installed" && find . -type f -o -type l | sed 's#^\.##' | sort) > "$work/installed.list"
for deb in "${packages[@]}"; do
  dpkg-deb --fsys-tarfile "$deb" | tar -t | grep -v '/$' | sed 's#^\.##'
done | sort > "$work/packaged.list"
duplicates=$(uniq -d "$work/packaged.list")
[[ -z $duplicates ]] || fail "in two packages: $duplicates"
if diff "$work/installed.list" <(sort -u "$work/packaged.list") > "$work/contents.diff"; then
  ok "the three packages hold the $(wc -l < "$work/installed.list") installed files, each once"
else
  fail "packages and cmake --install differ:"; cat "$work/contents.diff"
fi

# conffiles: exactly the files under the configuration folder.
for deb in "${packages[@]}"; do
  name=$(dpkg-deb -f "$deb" Package)
  dpkg-deb --fsys-tarfile "$deb" | tar -t | grep -v '/$' | sed 's#^\.##' |
    grep "^$config_dir/" | sort > "$work/$name.expected"
  dpkg-deb --ctrl-tarfile "$deb" | tar -xO ./conffiles 2>/dev/null | sed '/^$/d' | sort \
    > "$work/$name.conffiles"
  if diff "$work/$name.expected" "$work/$name.conffiles" > /dev/null; then
    ok "$name: $(wc -l < "$work/$name.conffiles") conffiles, every file under $config_dir"
  else
    fail "$name conffiles differ from its files under $config_dir:"
    diff "$work/$name.expected" "$work/$name.conffiles"
  fi
  depends=$(dpkg-deb -f "$deb" Depends)
  [[ $depends == *"libc6"* ]] || fail "$name: no library dependencies ($depends)"
  if [[ $name != teleop-common ]]; then
    [[ $depends == *"teleop-common (= $version)"* ]] || fail "$name does not depend on teleop-common"
  fi
done
[[ $(dpkg-deb -f "$work"/packages/teleop-master_*.deb Depends) == *libfastrtps* ]] ||
  fail "teleop-master does not depend on Fast DDS's library package"

if ((EUID != 0)); then
  echo "note: not root: dpkg's install and upgrade into a scratch root are not tried"
  ((failures == 0)) || exit 1
  exit 0
fi

# dpkg into a scratch root of its own (its own database; the libraries are not in it, hence
# --force-depends; the maintainer scripts run here with DPKG_ROOT set).
root="$work/root"
mkdir -p "$root/etc" "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers"
touch "$root/var/lib/dpkg/status" "$root/var/lib/dpkg/available"
dpkg_root() {
  dpkg --root="$root" --force-depends --force-script-chrootless --force-not-root \
    --log=/dev/null "$@" > "$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log"; return 1; }
}
dpkg_root -i "${packages[@]}" || fail "dpkg -i of the three packages"
grep -q '^teleop:' "$root/etc/passwd" 2>/dev/null && ok "postinst: the teleop user exists" ||
  fail "postinst made no teleop user"
security="$root$config_dir/security"
# Owner and group as numbers: the group is the scratch root's, not this machine's.
teleop_gid=$(awk -F: '$1 == "teleop" { print $3 }' "$root/etc/group" 2>/dev/null)
mode=$(stat -c '%a %u:%g' "$security" 2>/dev/null)
[[ -n $teleop_gid && $mode == "750 0:$teleop_gid" ]] &&
  ok "credentials folder 0750 root:teleop" || fail "credentials folder: '$mode' (teleop is gid '$teleop_gid')"

# An upgrade: the new version changes platform.yaml and slave.yaml; the site edited
# platform.yaml only.
echo "# edited on site" >> "$root$config_dir/platform.yaml"
upgraded=()
for deb in "${packages[@]}"; do
  name=$(dpkg-deb -f "$deb" Package)
  dpkg-deb -R "$deb" "$work/unpacked-$name"
  sed -i "s/^Version: .*/Version: $version+1/; s/(= $version)/(= $version+1)/" \
    "$work/unpacked-$name/DEBIAN/control"
  for file in platform.yaml slave.yaml; do
    [[ -f $work/unpacked-$name$config_dir/$file ]] &&
      echo "# changed by the new release" >> "$work/unpacked-$name$config_dir/$file"
  done
  dpkg-deb -b "$work/unpacked-$name" "$work/$name-upgrade.deb" > /dev/null
  upgraded+=("$work/$name-upgrade.deb")
done
dpkg_root -i --force-confold "${upgraded[@]}" || fail "dpkg -i of the upgrade"
grep -q "edited on site" "$root$config_dir/platform.yaml" &&
  ! grep -q "changed by the new release" "$root$config_dir/platform.yaml" &&
  ok "upgrade: the edited platform.yaml is kept" || fail "upgrade replaced the edited platform.yaml"
grep -q "changed by the new release" "$root$config_dir/platform.yaml.dpkg-dist" 2>/dev/null &&
  ok "upgrade: the new platform.yaml is beside it as platform.yaml.dpkg-dist" ||
  fail "no platform.yaml.dpkg-dist"
grep -q "changed by the new release" "$root$config_dir/slave.yaml" &&
  ok "upgrade: the unedited slave.yaml is the new release's" || fail "slave.yaml not upgraded"

((failures == 0)) || { echo "$failures failure(s)"; exit 1; }
