<?xml version="1.0" encoding="UTF-8"?>
<!-- Open road for demand studies: SUMO's flows (sumo_scenarios/jinyu_open/
     demand.rou.xml, 2100 veh/h in all) scaled by demandScale. -->
<btwsim name="open Jinyu road, base demand" seed="1">
    <traffic sumocfg="../../sumo_scenarios/jinyu_open/jinyu_open.sumocfg" route="approach_in bridge approach_out"
             boundary="open" demandScale="1.0" steps="3600" warmup="600">
        <rule cell="7.5" vmax="5" p="0.25" lambda1="0.2" lambda2="0.05" laneChange="symmetric" pChange="1"/>
        <mix>
            <class vtype="heavy_truck" share="0.2"/>
            <class vtype="light_truck" share="0.2"/>
            <class vtype="sedan" share="0.6"/>
        </mix>
    </traffic>
</btwsim>
