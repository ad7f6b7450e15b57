#!/bin/bash
# Out of memory in `btwsim comfort` (a 2 s record): every failed allocation
# ends cleanly (tests/oom_lib.sh).
source "$(dirname "$0")/../cli_lib.sh"
source "$SRC/tests/oom_lib.sh" || die "no tests/oom_lib.sh"
awk 'BEGIN { pi = atan2(0, -1); print "t_s,ax_m/s2,ay_m/s2,az_m/s2";
  for (i = 0; i < 2000; i++) { t = i / 1000;
    printf "%.4f,%.6g,%.6g,%.6g\n", t, 0.1*sin(2*pi*t), 0.1*sin(4*pi*t), 0.5*sin(2*pi*6.31*t) } }' > seat.csv
oom_walk comfort "$BTW" comfort seat.csv
finish
