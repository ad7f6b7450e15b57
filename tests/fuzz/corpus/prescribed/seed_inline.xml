<btwsim name="load test" seed="3">
  <road year="8" length="400"/>
  <run dt="0.002" zoneBefore="60" zoneAfter="20"><prescribed deckStart="100"><vehicle vtype="heavy_truck" lane="0" front="50" speed="20"/><vehicle vtype="sedan" lane="1" front="20" depart="1.5" speed="27.5" accel="-2"/></prescribed></run>
</btwsim>
