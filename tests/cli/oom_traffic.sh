#!/bin/bash
# Out of memory in `btwsim traffic` (short ring, 15 steps): every failed
# allocation ends with a message, exit 1, no leak and no complete folder
# (tests/oom_lib.sh).
source "$(dirname "$0")/../cli_lib.sh"
source "$SRC/tests/oom_lib.sh" || die "no tests/oom_lib.sh"
cat > traffic.xml <<XML
<btwsim name="oom traffic" seed="4">
  <traffic sumocfg="$SRC/sumo_scenarios/short_ring/short_ring.sumocfg" route="approach_in bridge approach_out"
           boundary="periodic" occupancy="0.3" warmup="5" steps="10">
    <output spaceTime="true" statsInterval="5"/>
  </traffic>
</btwsim>
XML
oom_walk traffic "$BTW" traffic traffic.xml
finish
