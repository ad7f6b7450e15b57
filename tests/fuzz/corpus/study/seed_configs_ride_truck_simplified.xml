<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's "simplified model": the same truck and road as
     ride_truck_year8.xml without the suspension seat (comfort read from the
     body at the seat point), with the paper's factors 1.4, 1.4, 1.
     btwsim ride configs/ride_truck_simplified.xml -o simplified.out -->
<btwsim name="ride_truck_simplified" seed="1">
  <road year="8"/>
  <comfort factors="paper-health"/>
  <ride vtype="heavy_truck" speed="20" duration="60" lane="0" seat="simplified"/>
</btwsim>
