#!/bin/bash
# A SUMO server that stops answering over TraCI (here: SIGSTOP, as a user
# pausing sumo-gui's process, or a hang) ends the run within the TraCI
# timeout (BTW_TRACI_TIMEOUT_S, 3 s here; default 60 s): exit 1, one line
# naming the timeout, the server killed and reaped (not left stopped), no
# complete folder.  For `btwsim traffic --traci` and `btwsim run --traci`
# (which also shows run's --traci is taken: a SUMO server under btwsim).
source "$(dirname "$0")/../cli_lib.sh"
export OPENBLAS_NUM_THREADS=1
export BTW_TRACI_TIMEOUT_S=3
cat > long.xml <<XML
<btwsim seed="4"><traffic sumocfg="$SRC/sumo_scenarios/short_ring/short_ring.sumocfg" route="approach_in bridge approach_out"
  boundary="periodic" occupancy="0.3" warmup="5" steps="1000000"/>
  <bridge file="$SRC/configs/bridges/ss_beam.xml"/>
  <run duration="100000" settle="1" dt="0.01" zoneBefore="20" zoneAfter="20"/></btwsim>
XML
for cmd in traffic run; do
  "$BTW" $cmd long.xml -o "o_$cmd" --traci --quiet --force > /dev/null 2> err.txt &
  pid=$!
  server=
  for i in $(seq 1 150); do server=$(pgrep -P $pid -x sumo) && break; sleep 0.1; done
  [ -n "$server" ] || { kill $pid; die "$cmd: no SUMO server under btwsim ($pid): $(cat err.txt)"; }
  sleep 2
  kill -STOP "$server"
  t0=$(date +%s%N)
  for i in $(seq 1 300); do kill -0 $pid 2> /dev/null || break; sleep 0.1; done
  if kill -0 $pid 2> /dev/null; then kill $pid; kill -CONT "$server"; die "$cmd: btwsim still runs 30 s after its SUMO stopped"; fi
  wait $pid; rc=$?
  took=$(( ($(date +%s%N) - t0) / 1000000 )) # ms
  check "$cmd: exit 1 after ${took} ms ($(cat err.txt))" test $rc = 1
  check "$cmd: ended within the timeout and a few seconds (${took} ms)" test "$took" -lt 10000
  check "$cmd: one line naming SUMO, the time and the timeout" \
    grep -Eq "^btwsim $cmd: error: SUMO: [a-z ]+ at t = [0-9.]+ s: .*SUMO did not answer for 3 s, the TraCI timeout \(BTW_TRACI_TIMEOUT_S\)" err.txt
  check "$cmd: one line on stderr" test "$(grep -c '' err.txt)" = 1
  check "$cmd: the server is gone (killed and reaped)" bash -c "! kill -0 $server 2> /dev/null"
  check "$cmd: FAILED says so, no complete folder" bash -c "grep -q 'TraCI timeout' o_$cmd.partial/FAILED && test ! -e o_$cmd"
done
# a bad value is refused before any work
BTW_TRACI_TIMEOUT_S=soon "$BTW" traffic long.xml -o bad --traci > /dev/null 2> err.txt; rc=$?
check "a bad BTW_TRACI_TIMEOUT_S: exit 2 ($(cat err.txt))" test $rc = 2
check "a bad BTW_TRACI_TIMEOUT_S: named" grep -q "BTW_TRACI_TIMEOUT_S = 'soon': expected seconds in \[0.1, 1e6\]" err.txt
finish
