#!/usr/bin/env bash
# Fuzz one parser longer than CI does (docs/fuzzing.md).
#
#   tools/fuzz.sh TARGET [SECONDS | -runs=N] [extra libFuzzer options...]
#   tools/fuzz.sh list
#
# TARGET: study, modal, import, vtype, comfort_csv, prescribed.  Builds
# build-fuzz/ with clang and BTW_FUZZ=ON (libFuzzer + ASan + UBSan), then
# runs tests/fuzz/fuzz_TARGET under `nice -n 10` on one core, starting from
# the stored corpus tests/fuzz/corpus/TARGET/ (read, never written) and a
# working corpus build-fuzz/fuzz-work/TARGET/ (new inputs go there).
# Crashes, timeouts and leaks land in build-fuzz/fuzz-artifacts/TARGET/;
# minimise one with
#   build-fuzz/tests/fuzz/fuzz_TARGET -minimize_crash=1 -runs=100000 FILE
# and store the result in tests/fuzz/corpus/TARGET/ with the fix: the
# replay test (ctest -L fuzz) then keeps it fixed.  Default: 600 s.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
targets="study modal import vtype comfort_csv prescribed"
if [ $# -lt 1 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
t=$1; shift
if [ "$t" = list ]; then echo "$targets"; exit 0; fi
case " $targets " in *" $t "*) ;; *) echo "fuzz.sh: unknown target '$t' (one of: $targets)" >&2; exit 2;; esac
limit=-max_total_time=600
if [ $# -gt 0 ]; then
  case $1 in
    -runs=*) limit=$1; shift;;
    *[!0-9]*) ;;
    *) limit=-max_total_time=$1; shift;;
  esac
fi
# the longest input worth trying per target (bytes): the real files' size
case $t in
  study|vtype) max_len=8192;;
  *) max_len=4096;;
esac
b=$root/build-fuzz
if [ ! -f "$b/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBTW_FUZZ=ON >/dev/null
fi
nice -n 10 cmake --build "$b" -j2 --target "fuzz_$t" >/dev/null
work=$b/fuzz-work/$t art=$b/fuzz-artifacts/$t
mkdir -p "$work" "$art"
dict=$b/fuzz-work/$t.dict
cat "$root/tests/fuzz/dict/$t.dict" > "$dict"
case $t in study|vtype|prescribed) cat "$root/tests/fuzz/dict/xml.dict" >> "$dict";; esac
# a small quarantine and short allocation stacks: on this 2-core machine
# page faults and unwinding, not the parsers, set the pace (4x the runs)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:quarantine_size_mb=8:malloc_context_size=4}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/lsan.supp:print_suppressions=0}
set -x
exec nice -n 10 "$b/tests/fuzz/fuzz_$t" "$limit" -max_len=$max_len -rss_limit_mb=2048 -timeout=10 \
  -dict="$dict" -artifact_prefix="$art/" -print_final_stats=1 "$@" "$work" "$root/tests/fuzz/corpus/$t"
