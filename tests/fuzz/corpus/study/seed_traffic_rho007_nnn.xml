<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's traffic case: occupancy 0.07 on the Jinyu ring, with the next-nearest neighbour (lambda2 = 0.05). -->
<btwsim name="traffic rho=0.07 nnn" seed="1">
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
</btwsim>
