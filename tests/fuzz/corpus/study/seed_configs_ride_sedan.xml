<?xml version="1.0" encoding="UTF-8"?>
<!-- A sedan (single-mass 3-D vehicle, Table 2) at 25 m/s over 1500 m of the
     fast lane in year 13 of Table 4.
     btwsim ride configs/ride_sedan.xml -o sedan.out -->
<btwsim name="ride_sedan" seed="1">
  <road year="13"/>
  <comfort/>
  <ride vtype="sedan" speed="25" distance="1500" lane="1"/>
</btwsim>
