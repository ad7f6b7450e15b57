<?xml version="1.0" encoding="UTF-8"?>
<!-- Answer case: the short ring (330 m, 2 lanes) at occupancy 0.3, seed 4,
     60 warm-up + 120 measured steps of the double-look-ahead rule. -->
<btwsim name="answers: traffic" seed="4">
  <traffic sumocfg="../../../sumo_scenarios/short_ring/short_ring.sumocfg" route="approach_in bridge approach_out"
           boundary="periodic" occupancy="0.3" warmup="60" steps="120">
    <output spaceTime="true" statsInterval="60"/>
  </traffic>
</btwsim>
