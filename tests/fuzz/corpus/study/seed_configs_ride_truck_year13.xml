<?xml version="1.0" encoding="UTF-8"?>
<!-- The heavy truck at 20 m/s on the slow lane in year 13 of Table 3 (the
     deteriorated surface): compare with ride_truck_year8.xml.
     btwsim ride configs/ride_truck_year13.xml -o truck13.out -->
<btwsim name="ride_truck_year13" seed="1">
  <road year="13"/>
  <comfort/>
  <ride vtype="heavy_truck" speed="20" duration="60" lane="0"/>
</btwsim>
