<routes>
<vType id="sedan" vClass="passenger" length="7.5" minGap="0" maxSpeed="37.5"
accel="7.5" decel="37.5" emergencyDecel="37.5" sigma="0" carFollowModel="Krauss" laneChangeModel="DK2008"
color="0,0.6,0">
<param key="btw.class" value="v3"/>
<param key="btw.cells" value="1"/>
<param key="btw.model" value="mass3"/>
<param key="btw.body.mass" value="1611"/>           
<param key="btw.susp.kx" value="434920"/>           
<param key="btw.susp.ky" value="434920"/>           
<param key="btw.susp.kz" value="434920"/>           
<param key="btw.susp.cx" value="5820"/>             
<param key="btw.susp.cy" value="5820"/>             
<param key="btw.susp.cz" value="5820"/>             
<param key="btw.body.hcg" value="0.55"/>             
<param key="btw.aero.area" value="2.2"/>            
<param key="btw.wind.psi" value="0 10 20 30 45 60 75 90 105 120 135 150 165 180"/>  
<param key="btw.aero.CD" value="0.32 0.36 0.42 0.46 0.45 0.35 0.18 0 -0.18 -0.3 -0.36 -0.34 -0.3 -0.28"/>
<param key="btw.aero.CS" value="0 0.4 0.79 1.17 1.65 1.98 2.16 2.2 2.13 1.94 1.63 1.19 0.62 0"/>
<param key="btw.aero.CL" value="0.1 0.15 0.25 0.35 0.5 0.6 0.65 0.65 0.6 0.5 0.4 0.25 0.15 0.1"/>
<param key="btw.aero.CR" value="0 0.12 0.24 0.35 0.5 0.59 0.65 0.66 0.64 0.58 0.49 0.36 0.19 0"/>
<param key="btw.aero.CP" value="-0.05 -0.08 -0.12 -0.15 -0.18 -0.2 -0.2 -0.2 -0.18 -0.15 -0.1 -0.05 0 0.05"/>
<param key="btw.aero.CY" value="0 -0.2 -0.35 -0.45 -0.5 -0.4 -0.2 0 0.2 0.4 0.5 0.45 0.25 0"/>
<param key="btw.spath" value="0"/>                  
<param key="btw.spath.aMin" value="0.0025"/>        
<param key="btw.spath.aMax" value="0.005"/>         
<param key="btw.spath.lMin" value="6.65"/>          
<param key="btw.spath.lMax" value="10"/>            
</vType>
</routes>
