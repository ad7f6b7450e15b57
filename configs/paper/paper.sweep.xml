<?xml version="1.0" encoding="UTF-8"?>
<!-- configs/paper/paper.sweep.xml — the paper's cases (§4.3–4.8, Tables 6–8, Figs. 8–13) as one
     sweep over configs/default.xml: each tuple of the <zip> is one file of configs/paper/
     (in this order: base, base_simplified, rho015, rho015_simplified, rho030, nn, rho015_nn, U2.7, U2.7_simplified, year13, year13_simplified),
     each run with seeds 1, 2, 3 (the paper gives one realisation; three show the spread).
       btwsim sweep configs/paper/paper.sweep.xml -o paper.out
       mpirun -np 8 btwsim sweep configs/paper/paper.sweep.xml -o paper.out
     (the option "jobs 2" runs two cases at a time, "seed 1" one seed only: README.md).
     Full length: 600 s recorded per case (configs/default.xml); the option
     "set run.duration=60" gives a quick look. -->
<sweep name="paper cases (Tables 6-8, Figs. 8-13)" study="../default.xml">
  <zip>
    <param path="traffic.occupancy" values="0.07 0.07 0.15 0.15 0.30 0.07 0.15 0.07 0.07 0.07 0.07"/>
    <param path="traffic.rule.lambda2" values="0.05 0.05 0.05 0.05 0.05 0 0 0.05 0.05 0.05 0.05"/>
    <param path="wind.U" values="17.6 17.6 17.6 17.6 17.6 17.6 17.6 2.7 2.7 17.6 17.6"/>
    <param path="road.year" values="8 8 8 8 8 8 8 8 8 13 13"/>
    <param path="run.seat" values="present simplified present simplified present present present present simplified present simplified"/>
  </zip>
  <seeds values="1 2 3"/>
</sweep>
