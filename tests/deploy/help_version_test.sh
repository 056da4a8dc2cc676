#!/usr/bin/env bash
# Every program answers --help (exit 0, its usage on standard output) and --version (exit 0,
# "NAME VERSION (git REVISION)" with this build tree's version and revision); the scripts
# from the source tree say they are the source tree's.
# usage: help_version_test.sh VERSION REVISION SOURCE_DIR PROGRAM...
set -uo pipefail
version=$1 revision=$2 source=$3
shift 3
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

check() {  # NAME EXPECTED_VERSION_TEXT COMMAND...
  local name=$1 expected=$2
  shift 2
  local out status
  out="$("$@" --help 2>/dev/null)"; status=$?
  [[ $status -eq 0 ]] || fail "$name --help exited $status"
  grep -qi "usage\|options" <<< "$out" || fail "$name --help printed no usage on stdout"
  out="$("$@" --version 2>&1)"; status=$?
  [[ $status -eq 0 ]] || fail "$name --version exited $status"
  [[ $out == "$name $expected" ]] || fail "$name --version said '$out', not '$name $expected'"
  echo "$name: --help 0, --version '$out'"
}

for program in "$@"; do
  check "$(basename "$program")" "$version (git $revision)" "$program"
done
check teleop-can-up "source tree" bash "$source/deploy/can/can-up.sh"
check teleop-pki "source tree" bash "$source/deploy/security/teleop-pki.sh"
((failures == 0)) || { echo "$failures failure(s)"; exit 1; }
