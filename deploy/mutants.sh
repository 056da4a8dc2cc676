#!/usr/bin/env bash
# The mutation check, run on purpose (not by CI): applies each mutant of a list (deploy/mutants.list
# by default) to the source tree, one at a time; rebuilds only the executables of the tests that
# must catch it (cmake --build BUILD --target ...), runs those tests (ctest -R), and restores the
# file, always (also on ^C or an error). A mutant is killed when a test fails, survives when
# they all pass; one that does not build is counted apart (a mutant to fix, not a catch), and
# one the list marks equivalent (behaves as the original does) is not run nor counted in the rate.
#   deploy/mutants.sh [--check] [--list FILE] [--build DIR] [NAME_REGEX]
#   deploy/mutants.sh --tally REPORT...
# --check only verifies that every mutant applies (its text occurs exactly once); NAME_REGEX
# picks mutants by name (grep -E). BUILD defaults to build/ci. Prints one line a mutant, the
# kill rate overall and by area (the name's part before the first dot); writes them to
# BUILD/mutants-report.txt. --tally prints the same summary of reports kept from several runs
# (a mutant's last line counts). Exit status 0 when every mutant applied was killed, 1 when one
# survived or did not build, 2 on bad usage or a list that does not apply.
# It edits the working tree: run it in a checkout where no one else is building.
set -uo pipefail
shopt -u patsub_replacement 2> /dev/null || true
caller_dir=$PWD
cd "$(dirname "${BASH_SOURCE[0]}")/.."
list=deploy/mutants.list
build=build/ci
check_only=0
pick=
tally=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --check) check_only=1 ;;
    --list) list=$2; shift ;;
    --build) build=$2; shift ;;
    --tally) tally=1 ;;
    -h | --help) sed -n '2,17p' "$0"; exit 0 ;;
    -*) echo "$0: unknown option $1" >&2; exit 2 ;;
    *) if ((tally)); then break; fi; pick=$1 ;;
  esac
  shift
done

# The summary of report lines ("NAME: VERDICT"; a name's last line counts): the counts, the
# kill rate (killed / (killed + survived)) overall and by area, and the survivors.
summarize() {
  awk '
    /^[A-Za-z0-9_]+\.[A-Za-z0-9_.]+: / {
      name = $0; sub(/: .*/, "", name)
      verdict = substr($0, length(name) + 3)
      if (!(name in verdicts)) order[++count] = name
      verdicts[name] = verdict
    }
    function rate(k, s) { return sprintf("%d/%d = %.1f %%", k, k + s, k + s ? 100 * k / (k + s) : 0) }
    END {
      for (i = 1; i <= count; ++i) {
        name = order[i]; area = name; sub(/\..*/, "", area); v = verdicts[name]
        if (!(area in seen)) { seen[area] = 1; areas[++area_count] = area }
        if (v ~ /^killed/) { ++k[area]; ++killed }
        else if (v == "SURVIVED") { ++s[area]; ++survived; survivors = survivors "  survived: " name "\n" }
        else if (v ~ /^equivalent/) { ++e[area]; ++equivalent }
        else { ++u[area]; ++unbuilt }
      }
      printf "mutants: %d, %d killed, %d survived, %d equivalent, %d did not build or had no test\n",
             count, killed, survived, equivalent, unbuilt
      printf "kill rate: %s\n", rate(killed, survived)
      for (j = 1; j <= area_count; ++j) {
        a = areas[j]
        printf "  %-20s %2d mutants, kill rate %s, %d equivalent, %d did not build\n",
               a ":", k[a] + s[a] + e[a] + u[a], rate(k[a], s[a]), e[a], u[a]
      }
      printf "%s", survivors
    }' "$@"
}
if ((tally)); then
  [[ $# -gt 0 ]] || { echo "$0: --tally needs report files" >&2; exit 2; }
  reports=()
  for r in "$@"; do
    [[ $r == /* ]] || r=$caller_dir/$r
    [[ -f $r ]] || { echo "$0: no report $r" >&2; exit 2; }
    reports+=("$r")
  done
  summarize "${reports[@]}"
  exit 0
fi
[[ -f $list ]] || { echo "$0: no mutants list $list" >&2; exit 2; }
[[ $check_only -eq 1 || -f $build/CTestTestfile.cmake ]] ||
  { echo "$0: $build is not a configured build folder" >&2; exit 2; }
command -v jq > /dev/null || { echo "$0: jq is not installed (deploy/install-deps.sh)" >&2; exit 2; }

# ---- the list: parallel arrays, one entry a mutant
names=() files=() froms=() tos=() regexes=() equivalents=()
parse_error() { echo "$list:$1: $2" >&2; exit 2; }
flush() {
  [[ -n $name$file$from$to$regex ]] || return 0
  [[ -n $name && -n $file && -n $from && -n $regex && $have_to -eq 1 ]] ||
    parse_error "$start_line" "mutant ${name:-?} needs name, file, from, to and tests"
  names+=("$name") files+=("$file") froms+=("$from") tos+=("$to") regexes+=("$regex")
  equivalents+=("$equivalent")
}
name= file= from= to= regex= equivalent= have_to=0 start_line=0 line_no=0
while IFS= read -r line || [[ -n $line ]]; do
  ((++line_no))
  if [[ -z $line ]]; then
    flush
    name= file= from= to= regex= equivalent= have_to=0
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
    "equivalent: "*) equivalent=${line#equivalent: } ;;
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
killed=0 survived=0 unbuilt=0
all_targets=()
for i in "${!names[@]}"; do
  [[ -z $pick ]] || [[ ${names[$i]} =~ $pick ]] || continue
  if [[ -n ${equivalents[$i]} ]]; then
    echo "${names[$i]}: equivalent: ${equivalents[$i]}" | tee -a "$report"
    continue
  fi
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
  verdict=
  if ! cmake --build "$build" --target "${targets[@]}" > "$backup_dir/build.log" 2>&1; then
    verdict="DID NOT BUILD"
    ((++unbuilt))
    tail -n 15 "$backup_dir/build.log" | sed 's/^/    /'
  elif ctest --test-dir "$build" -R "${regexes[$i]}" --timeout 300 > "$backup_dir/test.log" 2>&1; then
    verdict=SURVIVED
    ((++survived))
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

summarize "$report" > "$backup_dir/summary"
tee -a "$report" < "$backup_dir/summary"
((survived == 0 && unbuilt == 0))
