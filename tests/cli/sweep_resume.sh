#!/bin/bash
# `btwsim sweep` resumes: a 2 x 2 sweep killed (SIGKILL to its process
# group, as a scheduler does) once its first case has finished is completed
# by running it again; the cases finished before the kill are not run again
# (status "resumed"; their summary.json, log and key untouched), the others
# are; the resumed table equals an uninterrupted sweep's apart from status
# and wall_s.  A third run resumes everything and starts nothing; a changed
# value list re-runs only the new cases, a changed base study all of them;
# --resume without a sweep folder is refused.
source "$(dirname "$0")/../cli_lib.sh"
SHORT_RING_SETTLE=2 short_ring_study 20 60 6 'length="330"' > ring.xml
cat > s.sweep.xml <<'XML'
<sweep name="ring 2x2" study="ring.xml">
  <param path="traffic.occupancy" values="0.2 0.3"/>
  <param path="run.seat" values="present simplified"/>
</sweep>
XML
# the sweep in its own process group, killed with it after the first case
setsid "$BTW" sweep s.sweep.xml -o out 2> first.err &
pid=$!
for _ in $(seq 1 600); do
  ls out/cases/*.key >/dev/null 2>&1 && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.1
done
kill -KILL -- -$pid 2>/dev/null
wait $pid 2>/dev/null
[ -f out/sweep.csv ] && die "the killed sweep left a table"
done_before=$(cd out/cases && ls *.key 2>/dev/null | sed 's/\.key$//' | sort)
[ -n "$done_before" ] || die "no case finished before the kill: $(cat first.err)"
[ "$(echo "$done_before" | wc -l)" -lt 4 ] || die "every case finished before the kill; nothing to resume"
sleep 1.1 # mtimes of anything rewritten now differ
stamp() { for c in $done_before; do stat -c '%n %Y %s' out/cases/$c/summary.json out/cases/$c.log out/cases/$c.key; done; }
stamp > before.txt

"$BTW" sweep s.sweep.xml -o out 2> second.err || die "the resumed sweep exited $?: $(cat second.err)"
stamp > after.txt
cmp -s before.txt after.txt || die "finished cases were touched: $(diff before.txt after.txt)"
n_done=$(echo "$done_before" | wc -l)
grep -q "^sweep: $n_done of 4 cases resumed from " second.err || die "no resume line: $(cat second.err)"
for c in $done_before; do
  grep -q "^$c,resumed," out/sweep.csv || die "$c not marked resumed: $(grep -v '^#' out/sweep.csv | cut -d, -f1-2)"
  grep -q "\] $c " second.err && die "$c was run again: $(cat second.err)"
done
[ "$(grep -c ',ok,' out/sweep.csv)" = $((4 - n_done)) ] || die "not every other case ran: $(cut -d, -f1-2 out/sweep.csv)"
pass "killed after $n_done case(s); the resumed sweep ran only the other $((4 - n_done))"

"$BTW" sweep s.sweep.xml -o ref 2> ref.err || die "reference sweep exited $?"
strip() { grep -v '^#' "$1" | sed 's/,[^,]*$//' | cut -d, -f1,3-; }
cmp <(strip ref/sweep.csv) <(strip out/sweep.csv) || die "the resumed table differs from an uninterrupted one: $(diff <(strip ref/sweep.csv) <(strip out/sweep.csv))"
pass "the resumed table equals an uninterrupted sweep's"

ls -l --time-style=full-iso out/cases > ls1.txt
"$BTW" sweep s.sweep.xml -o out --resume 2> third.err || die "third run exited $?: $(cat third.err)"
ls -l --time-style=full-iso out/cases > ls2.txt
grep -q '^sweep: 4 of 4 cases resumed' third.err || die "third run: $(cat third.err)"
cmp -s ls1.txt ls2.txt || die "the third run touched the cases: $(diff ls1.txt ls2.txt)"
[ "$(grep -c ',resumed,' out/sweep.csv)" = 4 ] || die "third run: not all resumed"
pass "a complete sweep run again starts nothing"

sed -i 's/values="0.2 0.3"/values="0.2 0.25"/' s.sweep.xml
"$BTW" sweep s.sweep.xml -o out 2> fourth.err || die "fourth run exited $?: $(cat fourth.err)"
grep -q '^sweep: 2 of 4 cases resumed' fourth.err || die "changed values: $(cat fourth.err)"
grep -q '^0.25_present_s4,ok,' out/sweep.csv && grep -q '^0.2_present_s4,resumed,' out/sweep.csv ||
  die "changed values: $(cut -d, -f1-2 out/sweep.csv)"
sed -i 's/duration="6"/duration="5"/' ring.xml
"$BTW" sweep s.sweep.xml -o out 2> fifth.err || die "fifth run exited $?: $(cat fifth.err)"
grep -q 'resumed' fifth.err && die "a changed base study resumed cases: $(cat fifth.err)"
[ "$(grep -c ',ok,' out/sweep.csv)" = 4 ] || die "changed base study: not every case ran again"
pass "changed values and a changed base study run again"

expect_error "--resume without a sweep folder" 2 "^btwsim sweep: error: --resume: output folder 'out' does not exist: nothing to resume$" \
  -- "$BTW" sweep s.sweep.xml --resume
finish
