<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's way of reporting (Tables 6-8): the heavy truck's occupant
     mass as the comfort point and the factors 1.4, 1.4, 1, at 20 m/s on the
     slow lane in year 8 (no bridge, no wind, no traffic here).  The other
     rows of Table 8: set road.year=13 and/or ride.seat=simplified, e.g.
       btwsim ride configs/ride_truck_paper.xml -o paper8.out
       btwsim ride configs/ride_truck_paper.xml -o paper13.out (set road.year=13) -->
<btwsim name="ride_truck_paper" seed="1">
  <road year="8"/>
  <comfort factors="paper-health"/>
  <ride vtype="heavy_truck" speed="20" duration="60" lane="0" comfortPoint="occupant"/>
</btwsim>
