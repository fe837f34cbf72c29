#!/usr/bin/env bash
# libFuzzer targets for the host-only readers (fuzz/): `case` (solver/case.hpp's parse_case and
# solver/axis_spec.hpp's build_axis_nodes) and `stl` (bodies/stl_reader.hpp's read_stl).
#   bash scripts/fuzz.sh [SECONDS]     fuzz each target for SECONDS (default 600), one after the
#                                      other; new crash, timeout and memory inputs go to
#                                      fuzz/findings/<target>/; exits 1 when there are any
#   bash scripts/fuzz.sh --regression  each target once over its seed corpus (what CI runs):
#                                      exits non-zero on any crash, leak, UB report or timeout
# Seeds: cases/*.toml and tests/data/bad_input/*.toml (case); every *.stl under tests/data and
# cases, and fuzz/seeds/stl/ (stl); plus fuzz/seeds/regressions/<target>/, the reproducers of
# earlier findings. Those listed in fuzz/seeds/regressions/OPEN (defects not fixed yet) stay out
# of the corpus; --regression runs each alone and reports whether it still fails, without
# failing itself, so a fixed defect is noticed and its line can be removed (the file then guards).
#
# The readers are compiled straight from their sources by clang with ASan + UBSan and libFuzzer
# into build-fuzz/ (PLUNGE_FUZZ_BUILD_DIR): no CMake, no Kokkos (linking clang's libFuzzer
# against the g++-built Kokkos is fragile; these translation units include no Kokkos header).
# toml++ is compiled header-only from Debian's headers (the same 3.3 source as its shared
# library) so that the parser itself is instrumented too.
# Installs clang and the compiler-rt runtime (libFuzzer's library is packaged apart from clang
# on bookworm, and only recommended by it) when missing, as root.
set -euo pipefail

log() { echo "[fuzz] $*" >&2; }

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
script="$root/scripts/fuzz.sh"
build=${PLUNGE_FUZZ_BUILD_DIR:-$root/build-fuzz}
CXX=${PLUNGE_FUZZ_CXX:-clang++}

mode=fuzz
seconds=600
case "${1:-}" in
  --regression) mode=regression ;;
  "") ;;
  *[!0-9]* | 0)
    echo "usage: bash scripts/fuzz.sh [SECONDS] | --regression" >&2; exit 2 ;;
  *) seconds=$1 ;;
esac

# --- packages (scripts/packages.sh, as scripts/bootstrap.sh) ---
PACKAGES=(clang libclang-rt-dev libtomlplusplus-dev)
# shellcheck source=scripts/packages.sh
source "$root/scripts/packages.sh"
ensure_packages "${PACKAGES[@]}"
runtime="$("$CXX" -print-resource-dir)/lib/linux/libclang_rt.fuzzer-$(uname -m).a"
[ -f "$runtime" ] || { log "no libFuzzer runtime at $runtime (Debian: libclang-rt-dev)"; exit 1; }

# --- build ---
# shellcheck disable=SC2054  # commas inside one flag
SAN=(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
CXXFLAGS=(-std=c++17 -O1 -g -Wall -Wextra "${SAN[@]}" -I"$root")
mkdir -p "$build/obj"

# Rebuilds OBJ when it is missing or older than its source, a header it includes, or this script.
compile() {
  local src=$1 obj=$2 dep; shift 2
  local flags="$CXX ${CXXFLAGS[*]} $*"
  if [ -f "$obj" ] && [ -f "$obj.d" ] && [ ! "$script" -nt "$obj" ] && [ "$(cat "$obj.flags" 2>/dev/null)" = "$flags" ]; then
    local stale=0
    for dep in $(sed -e 's/^[^:]*://' -e 's/\\$//' "$obj.d"); do
      [ "$dep" -nt "$obj" ] && { stale=1; break; }
    done
    [ $stale = 0 ] && return 0
  fi
  log "compiling ${src#"$root"/}"
  "$CXX" "${CXXFLAGS[@]}" "$@" -MMD -MF "$obj.d" -c "$src" -o "$obj"
  echo "$flags" > "$obj.flags"
}

# target -> its harness and the host sources it links (a subset of CMake's PLUNGE_HOST_SOURCES)
declare -A SOURCES=(
  [case]="fuzz/fuzz_case.cpp solver/case.cpp solver/toml_tree.cpp solver/axis_spec.cpp"
  [stl]="fuzz/fuzz_stl.cpp bodies/stl_reader.cpp"
)
TARGETS=(case stl)
for t in "${TARGETS[@]}"; do
  objs=()
  for src in ${SOURCES[$t]}; do
    obj="$build/obj/$(echo "$src" | tr / _).o"
    # libFuzzer's main only in the link; each object only its coverage instrumentation
    extra=(-fsanitize=fuzzer-no-link)
    if [ "$src" = solver/toml_tree.cpp ]; then
      extra+=(-DTOML_HEADER_ONLY=1)
      # toml++'s internal assertions are off, as in the Debian library plunge links (built with
      # NDEBUG): its parse_key asserts on a table header that starts with a control character
      # ("[\x01]") where the release build reports a parse error (fuzz/README.md). TOML_ASSERT is
      # defined away rather than NDEBUG set, under which clang would be told to assume what they
      # assert (__builtin_assume). PLUNGE_FUZZ_TOML_ASSERT=1 keeps them.
      [ "${PLUNGE_FUZZ_TOML_ASSERT:-0}" = 1 ] || extra+=('-DTOML_ASSERT(expr)=static_cast<void>(0)')
    fi
    compile "$root/$src" "$obj" "${extra[@]}"
    objs+=("$obj")
  done
  bin="$build/fuzz_$t"
  relink=0
  [ -f "$bin" ] || relink=1
  for obj in "${objs[@]}"; do [ "$obj" -nt "$bin" ] && relink=1; done
  if [ $relink = 1 ]; then
    log "linking build-fuzz/fuzz_$t"
    "$CXX" "${CXXFLAGS[@]}" -fsanitize=fuzzer "${objs[@]}" -o "$bin"
  fi
done

# --- seed corpora ---
open_list="$root/fuzz/seeds/regressions/OPEN"
open_entries() { [ -f "$open_list" ] && sed -e 's/#.*//' -e 's/[[:space:]]*$//' -e '/^$/d' "$open_list" || true; }
is_open() { open_entries | grep -qxF "$1"; }

# Copies the seeds of target $1 into the empty folder $2.
seed() {
  local t=$1 dir=$2 f n=0
  rm -rf "$dir"; mkdir -p "$dir"
  local files=()
  if [ "$t" = case ]; then
    files+=("$root"/cases/*.toml)
    [ -d "$root/tests/data/bad_input" ] && files+=("$root"/tests/data/bad_input/*.toml)
  else
    local where=("$root/cases")
    [ -d "$root/tests/data" ] && where+=("$root/tests/data")
    while IFS= read -r -d '' f; do files+=("$f"); done < <(find "${where[@]}" -type f -iname '*.stl' -print0 | sort -z)
    files+=("$root"/fuzz/seeds/stl/*)
  fi
  [ -d "$root/fuzz/seeds/regressions/$t" ] && files+=("$root/fuzz/seeds/regressions/$t"/*)
  for f in "${files[@]}"; do
    [ -f "$f" ] || continue   # an unmatched glob
    is_open "$t/$(basename "$f")" && continue
    # flattened names: the same file name in two folders must not collide
    cp "$f" "$dir/$(echo "${f#"$root"/}" | tr / _)"
    n=$((n + 1))
  done
  echo $n
}

# One allocation over 100 MB is a finding (an axis of an accepted case should not need that);
# 2 GB in all, or 10 s on one input, too.
FLAGS=(-rss_limit_mb=2048 -malloc_limit_mb=100 -timeout=10)
status=0
if [ "$mode" = regression ]; then
  for t in "${TARGETS[@]}"; do
    dir="$build/regression/$t"
    n=$(seed "$t" "$dir")
    start=$(date +%s%N)
    if "$build/fuzz_$t" "${FLAGS[@]}" -runs=0 -artifact_prefix="$build/regression-$t-" "$dir" \
         > "$build/regression-$t.log" 2>&1; then
      ms=$((($(date +%s%N) - start) / 1000000))
      log "$t: $n seed(s) pass ($((ms / 1000)).$(printf %03d $((ms % 1000))) s)"
    else
      log "$t: FAILED over its $n seed(s); the report (build-fuzz/regression-$t.log):"
      # the error, the frames in plunge's and toml++'s code, and where the input was written
      grep -E '^(==[0-9]+== ?ERROR|SUMMARY|.*runtime error|fuzz_[a-z]+:|terminate called|  what\(\)|.*Test unit written)|#[0-9]+ .* in (plunge|toml|LLVMFuzzerTestOneInput)' \
        "$build/regression-$t.log" | head -30 >&2 || tail -40 "$build/regression-$t.log" >&2
      status=1
    fi
  done
  for entry in $(open_entries); do
    t=${entry%%/*}
    f="$root/fuzz/seeds/regressions/$entry"
    [ -f "$f" ] || { log "OPEN lists $entry, which is not in fuzz/seeds/regressions/"; status=1; continue; }
    if "$build/fuzz_$t" "${FLAGS[@]}" "$f" > "$build/open.log" 2>&1; then
      log "open finding $entry no longer fails: remove its line from fuzz/seeds/regressions/OPEN"
    else
      log "open finding $entry still fails (known, not counted)"
    fi
  done
  exit $status
fi

# One target at a time, one process (one core). libFuzzer stops at its first finding, so a run
# that ends early is restarted for the time left, from the grown corpus (its fork mode would go on
# by itself but overruns -max_total_time by up to a job's length, tens of seconds).
for t in "${TARGETS[@]}"; do
  seeds="$build/seeds/$t"
  n=$(seed "$t" "$seeds")
  corpus="$build/corpus/$t"
  findings="$root/fuzz/findings/$t"
  mkdir -p "$corpus" "$findings"
  before=$(find "$findings" -type f | sort)
  logfile="$build/fuzz-$t.log"
  : > "$logfile"
  log "fuzzing $t for $seconds s from $n seed(s) (working corpus build-fuzz/corpus/$t, log build-fuzz/fuzz-$t.log)"
  start=$SECONDS runs=0 cov=0 ft=0
  while left=$((seconds - (SECONDS - start))); [ "$left" -gt 0 ]; do
    rc=0
    # -max_total_time ends a run up to a second or two late; `timeout` (SIGINT: libFuzzer still
    # prints its statistics) holds the target to SECONDS in all
    timeout -s INT "$left" "$build/fuzz_$t" "${FLAGS[@]}" -max_total_time="$left" -print_final_stats=1 \
      -dict="$root/fuzz/$t.dict" -artifact_prefix="$findings/" "$corpus" "$seeds" > "$build/fuzz-$t.part" 2>&1 || rc=$?
    cat "$build/fuzz-$t.part" >> "$logfile"
    r=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/fuzz-$t.part" | tail -n 1)
    [ -n "$r" ] || r=$(grep -oE '^#[0-9]+' "$build/fuzz-$t.part" | tail -n 1 | tr -d '#')
    runs=$((runs + ${r:-0}))
    # "#1234	NEW    cov: 456 ft: 789 corp: 12/3456b ...": coverage only grows, the corpus being kept
    c=$(grep -oE ' cov: [0-9]+ ft: [0-9]+' "$build/fuzz-$t.part" | tail -n 1 || true)
    if [ -n "$c" ]; then
      read -r _ c1 _ f1 <<< "$c"
      [ "$c1" -gt "$cov" ] && cov=$c1
      [ "$f1" -gt "$ft" ] && ft=$f1
    fi
    if [ $rc = 0 ] || [ $rc = 124 ]; then break; fi   # the time is up
    log "$t: a finding after $((SECONDS - start)) s: $(grep -m1 -E 'SUMMARY|^fuzz_[a-z]+:|what\(\)|runtime error' "$build/fuzz-$t.part" | cut -c1-160)"
    # a failure before libFuzzer's INITED line is an input of the corpus itself: it would fail again
    if ! grep -q 'INITED' "$build/fuzz-$t.part"; then
      log "$t: an input of the corpus fails as it is loaded; stopping (see build-fuzz/fuzz-$t.log)"; status=1; break
    fi
  done
  elapsed=$((SECONDS - start))
  new=$(comm -13 <(echo "$before") <(find "$findings" -type f | sort) | sed '/^$/d')
  kinds=$(for f in $new; do basename "$f" | sed 's/-.*//'; done | sort | uniq -c | awk '{printf "%s%s %s", (NR>1?", ":""), $1, $2}')
  echo "$t: $runs runs in $elapsed s ($((runs / (elapsed > 0 ? elapsed : 1))) exec/s), coverage $cov edges," \
       "$ft features, corpus $(find "$corpus" -type f | wc -l) inputs; findings: ${kinds:-none}" \
       "${new:+(new in fuzz/findings/$t/)}"
  [ -n "$new" ] && status=1
done
exit $status
