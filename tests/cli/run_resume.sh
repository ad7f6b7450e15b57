#!/bin/bash
# Checkpoint and resume of `btwsim run` (issue 11, long runs): a SUMO run on
# the short ring with wind and seat histories, killed with SIGKILL after a
# checkpoint and resumed with `--resume DIR`, and one stopped by SIGTERM and
# resumed with `--resume DIR.partial` and the study given again, end with
# every output file byte for byte that of the uninterrupted run — except
# summary.json's figures of the process, not of the results: "wall_s",
# "wall_s_by_part" (wall clock) and "process" (resumed or not, checkpoints
# written and their wall time), which are removed before comparing; its
# other lines are compared as text.  A prescribed run resumes the same way.
# Refused, exit 2, the folder unchanged: another seed or --set than the
# checkpoint's, a folder that is complete, one without a checkpoint.
source "$(dirname "$0")/../cli_lib.sh"

# long enough (settle 3 s + DURATION s of dynamics, about 2 s of wall time
# here) that a signal after the first checkpoint finds the run alive
DURATION=240
study() { # $1: extra attributes of <run>
  cat <<XML
<btwsim name="resume ring" seed="3">
  <traffic sumocfg="$SRC/sumo_scenarios/short_ring/short_ring.sumocfg" route="approach_in bridge approach_out"
           boundary="periodic" occupancy="0.3" warmup="40"/>
  <bridge file="$SRC/configs/bridges/ss_beam.xml"/>
  <road year="8"/>
  <wind U="20" direction="90"/>
  <run duration="$DURATION" settle="3" dt="0.005" zoneBefore="100" zoneAfter="20" checkpoint="0.2" ${1:-}>
    <seatHistory count="3"/>
  </run>
</btwsim>
XML
}
study > r.xml
"$BTW" run r.xml -o full --quiet 2> full.err || die "uninterrupted run failed: $(cat full.err)"
ls full/seat_*.csv > /dev/null 2>&1 || die "no seat history in the uninterrupted run"
[ ! -e full/checkpoint ] || die "the complete folder kept its checkpoint"

# same(): every file of full/ in $1/ (and no other), byte for byte but for
# summary.json's process figures
same() {
  local d=$1 ok=0
  [ "$(ls full)" = "$(ls "$d")" ] || { echo "files differ: $(ls full | tr '\n' ' ') / $(ls "$d" | tr '\n' ' ')"; return 1; }
  for f in full/*; do
    b=$(basename "$f")
    [ "$b" = summary.json ] && continue
    cmp -s "$f" "$d/$b" || { echo "$b differs"; ok=1; }
  done
  $PY - full/summary.json "$d/summary.json" <<'PY' || ok=1
import json, sys
WALL = ("wall_s", "wall_s_by_part", "process")
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["process"]["resumed"] is True, b["process"]
for k in WALL:
    a.pop(k), b.pop(k)
assert a == b, [k for k in a if a[k] != b.get(k)]
la = [l for l in open(sys.argv[1]) if not any(f'"{k}"' in l for k in WALL)]
lb = [l for l in open(sys.argv[2]) if not any(f'"{k}"' in l for k in WALL)]
assert la == lb, "summary.json's other lines differ as text"
PY
  return $ok
}

# start a run of $1 into $2, wait for a checkpoint, then signal $3 (the
# dynamics run from t_end - (DURATION + 3) s: settle 3 s + duration)
kill_after_checkpoint() { # $4: seconds to wait after the checkpoint (default 0.3)
  local xml=$1 dir=$2 sig=$3 n=0
  "$BTW" run "$xml" -o "$dir" --quiet 2> "$dir.err" &
  local pid=$!
  while [ ! -f "$dir.partial/checkpoint" ] && kill -0 $pid 2>/dev/null && [ $n -lt 3000 ]; do sleep 0.02; n=$((n + 1)); done
  if [ ! -f "$dir.partial/checkpoint" ]; then
    echo "no checkpoint in $dir.partial before the signal (run alive: $(kill -0 $pid 2>/dev/null && echo yes || echo no); $(cat "$dir.err"))" >&2
  fi
  sleep "${4:-0.3}"
  kill -"$sig" $pid 2>/dev/null
  wait $pid
}

set +e
kill_after_checkpoint r.xml k KILL; rc=$?
set -e
[ "$rc" = 137 ] || die "the run was not killed (exit $rc): it ended before"
[ -f k.partial/checkpoint ] || die "no checkpoint in k.partial"
"$BTW" run --resume k 2> k2.err > k2.out || die "resume after SIGKILL failed: $(cat k2.err)"
grep -q "run: resumed at t = " k2.err || die "no resume line: $(cat k2.err)"
$PY -c "import sys,re; m=re.search(r'resumed at t = ([0-9.]+) s \(of ([0-9.]+) s\)', open('k2.err').read()); t, e = map(float, m.groups()); sys.exit(0 if e - $DURATION - 3 + 0.2 < t < e - 1 else 1)" ||
  die "the checkpoint was not mid-way through the dynamics: $(grep resumed k2.err)"
same k || die "resumed after SIGKILL: results differ from the uninterrupted run"
pass "killed (SIGKILL) after a checkpoint and resumed: every file equals the uninterrupted run's ($(grep -o 'resumed at t = [0-9.]* s' k2.err))"

set +e
kill_after_checkpoint r.xml t TERM; rc=$?
set -e
[ "$rc" = 143 ] || die "SIGTERM: exit $rc"
grep -q "go on with: btwsim run --resume t" t.partial/FAILED || die "FAILED after SIGTERM: $(cat t.partial/FAILED)"
"$BTW" run r.xml --resume t.partial --quiet 2> t2.err || die "resume after SIGTERM failed: $(cat t2.err)"
same t || die "resumed after SIGTERM: results differ from the uninterrupted run"
pass "stopped by SIGTERM and resumed (study given again): every file equals the uninterrupted run's"

# refusals: exit 2, one line, the folder as it was
set +e
kill_after_checkpoint r.xml x KILL > /dev/null
set -e
before=$(cd x.partial && md5sum * | md5sum)
refuse() { # $1 name, $2 regex, then the command
  local name=$1 regex=$2; shift 2
  set +e
  "$@" > /dev/null 2> ref.err
  local rc=$?
  set -e
  if [ "$rc" != 2 ]; then fail "$name: exit $rc ($(cat ref.err))"; return; fi
  if [ "$(grep -c . ref.err)" != 1 ] || ! grep -Eq -- "$regex" ref.err; then fail "$name: $(cat ref.err)"; return; fi
  if [ "$(cd x.partial && md5sum * | md5sum)" != "$before" ]; then fail "$name: the folder changed"; return; fi
  pass "$name refused: $(cat ref.err)"
}
refuse "another seed" "cannot be resumed with this configuration: its checkpoint was written for study" \
  "$BTW" run r.xml --seed 9 --resume x
refuse "another --set" "cannot be resumed with this configuration" "$BTW" run r.xml --set run.duration=50 --resume x
refuse "--set without the study" "without STUDY.xml takes the checkpoint's study" "$BTW" run --set run.dt=0.01 --resume x
refuse "a complete folder" "'full' cannot be resumed: it is complete already" "$BTW" run --resume full
mkdir empty && refuse "no such run" "cannot be resumed: there is no 'nothing.partial'" "$BTW" run --resume nothing
"$BTW" run --resume x --quiet 2> x2.err || fail "x does not resume after the refusals: $(cat x2.err)"

# prescribed traffic (no SUMO) resumes the same way (slow vehicles: a run
# of about a second, so that the kill finds it alive)
cat > p.xml <<XML
<btwsim name="resume prescribed" seed="5">
  <bridge file="$SRC/configs/bridges/ss_beam.xml"/>
  <road year="8" length="400"/>
  <run dt="0.002" zoneBefore="60" zoneAfter="20" checkpoint="0.1">
    <seatHistory count="2"/>
    <prescribed deckStart="100">
      <vehicle vtype="heavy_truck" front="50" speed="0.5"/>
      <vehicle vtype="sedan" lane="1" front="20" depart="1.5" speed="0.6"/>
    </prescribed>
  </run>
</btwsim>
XML
rm -rf full
"$BTW" run p.xml -o full --quiet 2> pf.err || die "prescribed run failed: $(cat pf.err)"
set +e
kill_after_checkpoint p.xml pk KILL 0.05; rc=$?
set -e
if [ "$rc" = 137 ]; then
  "$BTW" run --resume pk --quiet 2> pk2.err || die "prescribed resume failed: $(cat pk2.err)"
  same pk || die "prescribed: resumed results differ"
  pass "a prescribed run killed after a checkpoint and resumed equals the uninterrupted one"
else
  fail "the prescribed run ended (exit $rc) before it could be killed"
fi
finish
