<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's base-case wind (U = 17.6 m/s, a cross wind, paper §4.5) over
     the default Jinyu bridge (configs/bridges/jinyu.xml, whose <aero> gives
     the deck data): `btwsim wind configs/wind_example.xml` writes the field
     alone; `tools/plot_wind.py DIR` plots it.  The weak-wind case of Table 7:
     set wind.U=2.7.  Every attribute below is the default, shown for reference. -->
<btwsim name="wind_example" seed="1">
  <wind U="17.6" direction="90" height="50" z0="0.01" rho="1.225" duration="600" dt="0.05" fmax="2.5" dx="6"
        approaches="field" vehicleFactor="1">
    <u spectrum="kaimal" decay="16"/>
    <w spectrum="panofsky" decay="8"/>
    <output points="0 301 602 903 1204" every="2" modes="6"/>
  </wind>
</btwsim>
