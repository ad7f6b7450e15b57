#!/bin/bash
# Out of memory in `btwsim wind` (a small field over a short girder): every
# failed allocation ends cleanly (tests/oom_lib.sh).
source "$(dirname "$0")/../cli_lib.sh"
source "$SRC/tests/oom_lib.sh" || die "no tests/oom_lib.sh"
cat > wind.xml <<XML
<btwsim seed="3">
  <bridge>
    <deck length="120"/>
    <girder spans="120" elementsPerSpan="8" E="2.1e11" G="8e10" A="1" Iy="2" Iz="20" J="3" mass="1e4" massInertia="5e5"/>
    <fe modes="3"/>
    <aero B="20" D="2.5"><flutter theodorsen="true"/></aero>
  </bridge>
  <wind U="20" duration="20" dt="0.1" fmax="2" dx="20" approaches="none">
    <u decay="10"/>
    <output points="0 60 120" modes="3"/>
  </wind>
</btwsim>
XML
oom_walk wind "$BTW" wind wind.xml
finish
