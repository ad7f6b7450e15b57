#!/bin/bash
# Out of memory in `btwsim run` with prescribed traffic (two vehicles over
# the shipped girder): every failed allocation ends cleanly
# (tests/oom_lib.sh).
source "$(dirname "$0")/../cli_lib.sh"
source "$SRC/tests/oom_lib.sh" || die "no tests/oom_lib.sh"
cat > run.xml <<XML
<btwsim name="oom run" seed="3">
  <bridge file="$SRC/configs/bridges/ss_beam.xml"/>
  <road year="8" length="400"/>
  <run dt="0.005" zoneBefore="60" zoneAfter="20"><prescribed deckStart="100"><vehicle vtype="heavy_truck" lane="0" front="50" speed="30"/><vehicle vtype="sedan" lane="1" front="20" depart="0.5" speed="30"/></prescribed></run>
</btwsim>
XML
oom_walk run "$BTW" run run.xml
finish
