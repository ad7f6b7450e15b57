<?xml version="1.0" encoding="UTF-8"?>
<!-- The heavy truck (24 DOFs, suspension seat) at 20 m/s on the slow lane in
     year 8 of Table 3: seat and body accelerations and the ISO comfort table.
     btwsim ride configs/ride_truck_year8.xml -o truck8.out -->
<btwsim name="ride_truck_year8" seed="1">
  <road year="8"/>
  <comfort/>
  <ride vtype="heavy_truck" speed="20" duration="60" lane="0"/>
</btwsim>
