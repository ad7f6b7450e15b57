<?xml version="1.0" encoding="UTF-8"?>
<!-- Answer case: the coupled run on the short ring (330 m, the 40 m simply
     supported beam as its bridge), occupancy 0.3, seed 4, year 8, 20 s
     recorded after 5 s of settling, dt = 5 ms. -->
<btwsim name="answers: run" seed="4">
  <traffic sumocfg="../../../sumo_scenarios/short_ring/short_ring.sumocfg" route="approach_in bridge approach_out"
           boundary="periodic" occupancy="0.3" warmup="60" steps="120"/>
  <bridge file="../../../configs/bridges/ss_beam.xml"/>
  <road year="8"/>
  <run duration="20" settle="5" dt="0.005" zoneBefore="100" zoneAfter="20"/>
</btwsim>
