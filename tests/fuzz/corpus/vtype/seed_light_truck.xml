<routes>
<vType id="light_truck" vClass="bus" length="15" minGap="0" maxSpeed="37.5"
accel="7.5" decel="37.5" emergencyDecel="37.5" sigma="0" carFollowModel="Krauss" laneChangeModel="DK2008"
color="0,0,1">
<param key="btw.class" value="v2"/>
<param key="btw.cells" value="2"/>
<param key="btw.model" value="mass3"/>
<param key="btw.body.mass" value="4870"/>           
<param key="btw.susp.kx" value="500000"/>           
<param key="btw.susp.ky" value="500000"/>           
<param key="btw.susp.kz" value="500000"/>           
<param key="btw.susp.cx" value="20000"/>             
<param key="btw.susp.cy" value="20000"/>             
<param key="btw.susp.cz" value="20000"/>             
<param key="btw.body.hcg" value="1.2"/>             
<param key="btw.aero.area" value="6.0"/>            
<param key="btw.wind.psi" value="0 10 20 30 45 60 75 90 105 120 135 150 165 180"/>  
<param key="btw.aero.CD" value="0.55 0.62 0.7 0.68 0.55 0.38 0.18 0 -0.18 -0.32 -0.42 -0.45 -0.45 -0.45"/>
<param key="btw.aero.CS" value="0 0.99 1.98 2.92 4.13 4.95 5.39 5.5 5.34 4.84 4.07 2.97 1.54 0"/>
<param key="btw.aero.CL" value="0.2 0.3 0.45 0.6 0.8 0.95 1.05 1.1 1.05 0.95 0.8 0.6 0.35 0.2"/>
<param key="btw.aero.CR" value="0 0.42 0.83 1.22 1.73 2.08 2.26 2.31 2.24 2.03 1.71 1.25 0.65 0"/>
<param key="btw.aero.CP" value="-0.08 -0.16 -0.24 -0.24 -0.28 -0.32 -0.34 -0.36 -0.32 -0.24 -0.16 -0.04 0.04 0.08"/>
<param key="btw.aero.CY" value="0 -0.35 -0.6 -0.75 -0.85 -0.65 -0.3 0 0.3 0.65 0.85 0.75 0.45 0"/>
<param key="btw.spath" value="0"/>                  
<param key="btw.spath.aMin" value="0.0025"/>        
<param key="btw.spath.aMax" value="0.005"/>         
<param key="btw.spath.lMin" value="6.65"/>          
<param key="btw.spath.lMax" value="10"/>            
</vType>
</routes>
