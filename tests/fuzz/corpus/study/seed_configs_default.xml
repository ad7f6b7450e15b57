<?xml version="1.0" encoding="UTF-8"?>
<!-- The default study: the paper's base case (§4.3–4.8, Tables 6–8, first
     rows).  The Jinyu bridge (configs/bridges/jinyu.xml, the default bridge),
     smooth traffic rho = 0.07 with the next-nearest neighbour (lambda2 =
     0.05) on the two-lane ring, the default mix, year 8 of Tables 3–4, the
     24-DOF truck with its suspension seat, the moderate cross wind U = 17.6
     m/s of §4.3–4.5 (configs/xsd/wind.xsd defaults); comfort of every driver reported
     both at the ISO 2631-1 seat surface (k = 1) and as the paper does (the
     occupant mass, k = 1.4/1.4/1).  `btwsim run configs/default.xml`;
     `btwsim traffic configs/default.xml` runs its traffic alone. -->
<btwsim name="paper base case: rho=0.07 nnn, year 8, U=17.6 m/s" seed="1">
    <traffic sumocfg="../sumo_scenarios/jinyu/jinyu.sumocfg" route="approach_in bridge approach_out"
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
    <wind U="17.6" direction="90"/>
    <comfort/>
    <run duration="600" settle="30" dt="0.005" seat="present"/>
</btwsim>
