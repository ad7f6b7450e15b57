<?xml version="1.0" encoding="UTF-8"?>
<!-- configs/paper/rho015_nn.xml — rho = 0.15 without the next-nearest neighbour (lambda2 = 0).  Section 4.3, Fig. 9 (rho = 0.15, dashed).
     Derived from configs/default.xml (the study format has no include: the file is whole);
     configs/paper/paper.sweep.xml runs this case as one of its zipped tuples. -->
<btwsim name="paper rho015_nn: rho=0.15 nn, year 8, U=17.6 m/s, present model" seed="1">
    <traffic sumocfg="../../sumo_scenarios/jinyu/jinyu.sumocfg" route="approach_in bridge approach_out"
             boundary="periodic" occupancy="0.15" steps="3600" warmup="auto">
        <rule cell="7.5" vmax="5" p="0.25" lambda1="0.2" lambda2="0" laneChange="symmetric" pChange="1"/>
        <mix>
            <class vtype="heavy_truck" share="0.2"/>
            <class vtype="light_truck" share="0.2"/>
            <class vtype="sedan" share="0.6"/>
        </mix>
        <output spaceTime="true" statsInterval="60"/>
        <fundamental from="0.02" to="0.9" points="23" steps="600" warmup="auto"/>
    </traffic>
    <road year="8"/>
    <wind U="17.6" direction="90"/>
    <comfort/>
    <run duration="600" settle="30" dt="0.005" seat="present"/>
</btwsim>
