<btwsim><run><prescribed routes="routes.rou.xml"/></run></btwsim>
%%
<routes><vehicle id="t1" type="bogus" departPos="base"/><vehicle type="sedan" departLane="2"/></routes>
