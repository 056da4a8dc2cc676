#!/usr/bin/env bash
# The mutation check, run on purpose (not by CI): applies each mutant of a list (deploy/mutants.list
# by default) to the source tree, one at a time; rebuilds only the executables of the tests that
# must catch it (cmake --build BUILD --target ...), runs those tests (ctest -R), and restores the
# file, always (also on ^C or an error). A mutant is killed when a test fails, survives when
# they all pass; one that does not build is counted apart (a mutant to fix, not a catch).
#   deploy/mutants.sh [--check] [--list FILE] [--build DIR] [NAME_REGEX]
# --check only verifies that every mutant applies (its text occurs exactly once); NAME_REGEX
# picks mutants by name (grep -E). BUILD defaults to build/ci. Prints one line a mutant and the
# kill rate; writes them to BUILD/mutants-report.txt. Exit status 0 when every mutant applied
# was killed, 1 when one survived or did not build, 2 on bad usage or a list that does not apply.
# It edits the working tree: run it in a checkout where no one else is building.
set -uo pipefail
shopt -u patsub_replacement 2> /dev/null || true
cd "$(dirname "${BASH_SOURCE[0]}")/.."
list=deploy/mutants.list
build=build/ci
check_only=0
pick=
while [[ $# -gt 0 ]]; do
  case $1 in
    --check) check_only=1 ;;
    --list) list=$2; shift ;;
    --build) build=$2; shift ;;
    -h | --help) sed -n '2,13p' "$0"; exit 0 ;;
    -*) echo "$0: unknown option $1" >&2; exit 2 ;;
    *) pick=$1 ;;
  esac
  shift
done
[[ -f $list ]] || { echo "$0: no mutants list $list" >&2; exit 2; }
[[ $check_only -eq 1 || -f $build/CTestTestfile.cmake ]] ||
  { echo "$0: $build is not a configured build folder" >&2; exit 2; }
command -v jq > /dev/null || { echo "$0: jq is not installed (deploy/install-deps.sh)" >&2; exit 2; }

# ---- the list: parallel arrays, one entry a mutant
names=() files=() froms=() tos=() regexes=()
parse_error() { echo "$list:$1: $2" >&2; exit 2; }
flush() {
  [[ -n $name$file$from$to$regex ]] || return 0
  [[ -n $name && -n $file && -n $from && -n $regex && $have_to -eq 1 ]] ||
    parse_error "$start_line" "mutant ${name:-?} needs name, file, from, to and tests"
  names+=("$name") files+=("$file") froms+=("$from") tos+=("$to") regexes+=("$regex")
}
name= file= from= to= regex= have_to=0 start_line=0 line_no=0
while IFS= read -r line || [[ -n $line ]]; do
  ((++line_no))
  if [[ -z $line ]]; then
    flush
    name= file= from= to= regex= have_to=0
    continue
  fi
  [[ $line == \#* ]] && continue
  [[ -z $name$file$from$to$regex ]] && start_line=$line_no
  case $line in
    "name: "*) name=${line#name: } ;;
    "file: "*) file=${line#file: } ;;
    "from: "*) from=${line#from: } ;;
    "to: "*) to=${line#to: }; have_to=1 ;;
    "to:") to=; have_to=1 ;;
    "tests: "*) regex=${line#tests: } ;;
    *) parse_error "$line_no" "not a key of a mutant: $line" ;;
  esac
done < "$list"
flush

# ---- every mutant must apply exactly once
bad=0
for i in "${!names[@]}"; do
  f=${files[$i]}
  if [[ ! -f $f ]]; then
    echo "${names[$i]}: no file $f" >&2; bad=1; continue
  fi
  content=$(< "$f")
  if [[ $content != *"${froms[$i]}"* ]]; then
    echo "${names[$i]}: the text is not in $f: ${froms[$i]}" >&2; bad=1; continue
  fi
  rest=${content#*"${froms[$i]}"}
  if [[ $rest == *"${froms[$i]}"* ]]; then
    echo "${names[$i]}: the text occurs more than once in $f" >&2; bad=1
  fi
done
((bad == 0)) || exit 2
if ((check_only)); then
  echo "${#names[@]} mutants, each applies once"
  exit 0
fi

# ---- the run
backup_dir=$(mktemp -d "${TMPDIR:-/tmp}/teleop-mutants.XXXXXX")
current=
restore() {
  if [[ -n $current ]]; then
    # A plain copy (a new mtime), so that the build sees the file changed back.
    cp "$backup_dir/original" "$current" && current=
  fi
}
finish() {
  local status=$?
  restore
  rm -rf "$backup_dir"
  exit "$status"
}
trap finish EXIT
trap 'echo "interrupted: the file is restored" >&2; exit 130' INT TERM

# The executables that a regex's tests run (gtest binaries, and the binaries that scripted
# tests get as arguments or in their environment), as build-relative paths: ninja targets.
build_abs=$(cd "$build" && pwd)
targets_for() {
  ctest --test-dir "$build" -N -R "$1" --show-only=json-v1 2> /dev/null |
    jq -r '.tests[] | (.command // [])[], ((.properties // [])[] | select(.name == "ENVIRONMENT") | .value[] | sub("^[^=]*="; ""))' |
    while IFS= read -r word; do
      [[ $word == "$build_abs"/* && -f $word && -x $word ]] && echo "${word#"$build_abs"/}"
    done | sort -u
}

report=$build/mutants-report.txt
: > "$report"
killed=0 survived=0 unbuilt=0 applied=0
survivors=() all_targets=()
for i in "${!names[@]}"; do
  [[ -z $pick ]] || [[ ${names[$i]} =~ $pick ]] || continue
  f=${files[$i]}
  mapfile -t targets < <(targets_for "${regexes[$i]}")
  if [[ ${#targets[@]} -eq 0 ]]; then
    echo "${names[$i]}: no test matches ${regexes[$i]}" | tee -a "$report"
    ((++unbuilt))
    continue
  fi
  all_targets+=("${targets[@]}")
  cp -p "$f" "$backup_dir/original"
  current=$f
  content=$(< "$f")
  printf '%s\n' "${content/"${froms[$i]}"/"${tos[$i]}"}" > "$f"
  ((++applied))
  verdict=
  if ! cmake --build "$build" --target "${targets[@]}" > "$backup_dir/build.log" 2>&1; then
    verdict="DID NOT BUILD"
    ((++unbuilt))
    tail -n 15 "$backup_dir/build.log" | sed 's/^/    /'
  elif ctest --test-dir "$build" -R "${regexes[$i]}" --timeout 300 > "$backup_dir/test.log" 2>&1; then
    verdict=SURVIVED
    ((++survived))
    survivors+=("${names[$i]}")
  else
    verdict="killed by $(grep -cE '\*\*\*(Failed|Timeout|Exception)' "$backup_dir/test.log") test(s)"
    ((++killed))
  fi
  restore
  echo "${names[$i]}: $verdict" | tee -a "$report"
done

# The build folder back to the sources as they are.
if [[ ${#all_targets[@]} -gt 0 ]]; then
  mapfile -t all_targets < <(printf '%s\n' "${all_targets[@]}" | sort -u)
  cmake --build "$build" --target "${all_targets[@]}" > "$backup_dir/build.log" 2>&1 ||
    echo "warning: rebuilding the original sources failed (see cmake --build $build)" >&2
fi

judged=$((killed + survived))
rate=$(awk -v k="$killed" -v n="$judged" 'BEGIN { printf "%.1f", n ? 100 * k / n : 0 }')
{
  echo "mutants: $applied applied, $killed killed, $survived survived, $unbuilt did not build or had no test"
  echo "kill rate: $killed/$judged = $rate %"
  for s in "${survivors[@]}"; do echo "  survived: $s"; done
} | tee -a "$report"
((survived == 0 && unbuilt == 0))
