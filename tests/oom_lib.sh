# Out-of-memory walk for tests/cli/oom_*.sh (sourced after cli_lib.sh; not a
# test itself).  oom_walk NAME CMD ARGS... runs `CMD ARGS -o out --quiet`
# once with BTW_ALLOC_COUNT=1 to learn its number of allocations A, then
# again with BTW_ALLOC_FAIL_AT=N for N = 1 .. OOM_DENSE and then with a
# stride, so that at most OOM_CASES runs are made (the last allocation is
# always tried); BTW_OOM_ALL=1 tries every N (docs/testing.md).  Every
# failed allocation must end the command with exit status 1, one line on
# stderr saying "out of memory", no sanitizer report (a leak is one: LSan
# runs at exit in the sanitizer build), and no folder "out" (a complete
# output); a DIR.partial must hold FAILED.
OOM_DENSE=${OOM_DENSE:-12}
OOM_CASES=${OOM_CASES:-24}
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} # no re-exec per run (main.c)
oom_walk() {
  local name=$1; shift
  rm -rf out out.partial
  if ! BTW_ALLOC_COUNT=1 "$@" -o out --quiet >/dev/null 2>count.txt; then
    fail "$name: the run without a failure failed: $(cat count.txt)"; return
  fi
  local total
  total=$(sed -n 's/^btwsim: \([0-9]*\) allocations$/\1/p' count.txt)
  if [ -z "$total" ] || [ "$total" -lt 1 ]; then fail "$name: no allocation count: $(cat count.txt)"; return; fi
  local ns="" n
  if [ "${BTW_OOM_ALL:-0}" = 1 ] || [ "$total" -le "$OOM_CASES" ]; then
    ns=$(seq 1 "$total")
  else
    local rest=$((OOM_CASES - OOM_DENSE - 1))
    local stride=$(((total - OOM_DENSE + rest - 1) / rest))
    ns="$(seq 1 "$OOM_DENSE") $(seq $((OOM_DENSE + stride)) "$stride" $((total - 1))) $total"
  fi
  local tried=0 bad=0
  for n in $ns; do
    tried=$((tried + 1))
    rm -rf out out.partial
    BTW_ALLOC_FAIL_AT=$n "$@" -o out --quiet >stdout.txt 2>stderr.txt
    local rc=$? why=""
    if [ "$rc" != 1 ]; then why="exit $rc, expected 1"
    elif grep -Eq 'Sanitizer|runtime error|Segmentation|Aborted|double free|invalid pointer' stderr.txt; then why="sanitizer or libc report"
    elif [ "$(grep -c . stderr.txt)" != 1 ]; then why="$(grep -c . stderr.txt) lines on stderr"
    elif ! grep -q 'out of memory' stderr.txt; then why="no 'out of memory' in the message"
    elif [ -e out ]; then why="a folder 'out' was left as if complete"
    elif [ -d out.partial ] && [ ! -f out.partial/FAILED ]; then why="out.partial without FAILED"
    fi
    if [ -n "$why" ]; then
      bad=$((bad + 1))
      fail "$name: allocation $n of $total failed: $why: $(head -c 600 stderr.txt)"
    fi
  done
  echo "$name: $tried out-of-memory cases of $total allocations tried, $bad failed"
  [ "$bad" = 0 ] && pass "$name: every failed allocation ended cleanly"
}
