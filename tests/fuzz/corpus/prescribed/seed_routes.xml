<btwsim name="load test" seed="3">
  <run dt="0.002"><prescribed deckStart="100" routes="routes.rou.xml"><vehicle vtype="light_truck" front="0" speed="10"/></prescribed></run>
</btwsim>
%%
<routes>
  <vehicle id="t1" type="heavy_truck" depart="0" departLane="0" departPos="50" departSpeed="20"/>
  <vehicle id="c1" type="sedan" depart="1.5" departLane="1" departPos="20" departSpeed="27.5"/>
</routes>
