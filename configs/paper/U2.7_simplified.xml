<?xml version="1.0" encoding="UTF-8"?>
<!-- configs/paper/U2.7_simplified.xml — weak wind U = 2.7 m/s, simplified vehicle model.  Table 7, U = 2.7 m/s "simplified model".
     Derived from configs/default.xml (the study format has no include: the file is whole);
     configs/paper/paper.sweep.xml runs this case as one of its zipped tuples. -->
<btwsim name="paper U2.7_simplified: rho=0.07 nnn, year 8, U=2.7 m/s, simplified model" seed="1">
    <traffic sumocfg="../../sumo_scenarios/jinyu/jinyu.sumocfg" route="approach_in bridge approach_out"
             boundary="periodic" occupancy="0.07" steps="3600" warmup="auto">
        <rule cell="7.5" vmax="5" p="0.25" lambda1="0.2" lambda2="0.05" laneChange="symmetric" pChange="1"/>
        <mix>
            <class vtype="heavy_truck" share="0.2"/>
            <class vtype="light_truck" share="0.2"/>
            <class vtype="sedan" share="0.6"/>
        </mix>
        <output spaceTime="true" statsInterval="60"/>
        <fundamental from="0.02" to="0.9" points="23" steps="600" warmup="auto"/>
    </traffic>
    <road year="8"/>
    <wind U="2.7" direction="90"/>
    <comfort/>
    <run duration="600" settle="30" dt="0.005" seat="simplified"/>
</btwsim>
