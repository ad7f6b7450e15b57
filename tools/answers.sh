#!/bin/bash
# Answer files: run the small cases of tests/answers/ and compare selected
# figures of their outputs with the stored answers, each within its stated
# tolerance (tools/answers.py says how; each case's answers.txt says why).
#
#   bash tools/answers.sh [--btwsim PATH] [CASE...]           check (ctest does this)
#   bash tools/answers.sh [--btwsim PATH] --update [CASE...]  regenerate the answers
#
# A case is a folder tests/answers/CASE/ with `run` (bash, run in a scratch
# folder with $BTW the program, $SRC the source tree, $CASE the case folder;
# it writes its outputs into ./out) and `answers.txt`.  PATH defaults to
# build/btwsim.  --update rewrites only the VALUE column, after a run that
# must succeed; review the diff (git diff tests/answers) before committing.
set -uo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
BTW=$SRC/build/btwsim
update=0
cases=()
while [ $# -gt 0 ]; do
  case $1 in
    --btwsim) BTW=$2; shift 2 ;;
    --update) update=1; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) cases+=("$1"); shift ;;
  esac
done
BTW=$(cd "$(dirname "$BTW")" && pwd)/$(basename "$BTW")
[ -x "$BTW" ] || { echo "answers: no program $BTW (build first, or give --btwsim)" >&2; exit 2; }
if [ ${#cases[@]} -eq 0 ]; then
  for d in "$SRC"/tests/answers/*/; do cases+=("$(basename "$d")"); done
fi
export BTW SRC OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
fails=0
for c in "${cases[@]}"; do
  CASE=$SRC/tests/answers/$c
  [ -f "$CASE/run" ] && [ -f "$CASE/answers.txt" ] || { echo "FAIL: $c: no $CASE/run or answers.txt" >&2; fails=$((fails + 1)); continue; }
  work=$(mktemp -d)
  if ! (cd "$work" && CASE=$CASE bash -e "$CASE/run" > run.log 2>&1); then
    echo "FAIL: $c: the run failed:" >&2; cat "$work/run.log" >&2
    fails=$((fails + 1)); rm -rf "$work"; continue
  fi
  if [ $update = 1 ]; then
    /usr/bin/python3 "$SRC/tools/answers.py" update "$CASE/answers.txt" "$work/out" || fails=$((fails + 1))
    echo "updated $c"
  else
    /usr/bin/python3 "$SRC/tools/answers.py" check "$CASE/answers.txt" "$work/out" || fails=$((fails + 1))
  fi
  rm -rf "$work"
done
[ $fails -eq 0 ] || { echo "$fails case(s) failed" >&2; exit 1; }
echo "all answers agree"
