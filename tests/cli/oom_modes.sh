#!/bin/bash
# Out of memory in `btwsim modes` (the shipped simply supported girder, and
# a --at table): every failed allocation ends cleanly (tests/oom_lib.sh).
source "$(dirname "$0")/../cli_lib.sh"
source "$SRC/tests/oom_lib.sh" || die "no tests/oom_lib.sh"
oom_walk modes "$BTW" modes "$SRC/configs/bridges/ss_beam.xml" --at 0,10,20
finish
