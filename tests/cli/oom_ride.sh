#!/bin/bash
# Out of memory in `btwsim ride` (a truck for 0.6 s on a generated road):
# every failed allocation ends cleanly (tests/oom_lib.sh).
source "$(dirname "$0")/../cli_lib.sh"
source "$SRC/tests/oom_lib.sh" || die "no tests/oom_lib.sh"
cat > ride.xml <<XML
<btwsim name="oom ride" seed="5">
  <road year="13" length="100" lanes="1"/>
  <comfort/>
  <ride vtype="heavy_truck" vtypes="$SRC/vtypes/classes.xml" speed="20" duration="0.5" settle="0.1" dt="0.002"/>
</btwsim>
XML
oom_walk ride "$BTW" ride ride.xml
finish
