<routes>
<vType id="heavy_truck" vClass="truck" length="15" minGap="0" maxSpeed="37.5"
accel="7.5" decel="37.5" emergencyDecel="37.5" sigma="0" carFollowModel="Krauss" laneChangeModel="DK2008"
color="1,0,0">
<param key="btw.class" value="v1"/>
<param key="btw.cells" value="2"/>
<param key="btw.model" value="truck24"/>
<param key="btw.body.mass" value="26745"/>          
<param key="btw.body.Iroll" value="61496"/>         
<param key="btw.body.Ipitch" value="172160"/>       
<param key="btw.body.Iyaw" value="61496"/>          
<param key="btw.body.hcg" value="1.5"/>             
<param key="btw.geom.l1" value="3.73"/>             
<param key="btw.geom.l2" value="1.12"/>             
<param key="btw.geom.s1" value="2.4"/>              
<param key="btw.geom.s2" value="2.4"/>              
<param key="btw.axle1.mass" value="710"/>           
<param key="btw.axle2.mass" value="800"/>           
<param key="btw.susp1.kx" value="102302"/>          
<param key="btw.susp1.ky" value="102302"/>          
<param key="btw.susp1.kz" value="242604"/>          
<param key="btw.susp1.cx" value="1690"/>            
<param key="btw.susp1.cy" value="1690"/>            
<param key="btw.susp1.cz" value="2190"/>            
<param key="btw.susp2.kx" value="1003031"/>         
<param key="btw.susp2.ky" value="1003031"/>         
<param key="btw.susp2.kz" value="1903172"/>         
<param key="btw.susp2.cx" value="5869"/>            
<param key="btw.susp2.cy" value="5869"/>            
<param key="btw.susp2.cz" value="7882"/>            
<param key="btw.tyre.kx" value="276770"/>           
<param key="btw.tyre.ky" value="276770"/>           
<param key="btw.tyre.kz" value="276770"/>           
<param key="btw.tyre.cx" value="1990"/>             
<param key="btw.tyre.cy" value="1990"/>             
<param key="btw.tyre.cz" value="1990"/>             
<param key="btw.tyre.radius" value="0.52"/>         
<param key="btw.tyre.patchLength" value="0.345"/>   
<param key="btw.tyre.patchWidth" value="0.24"/>     
<param key="btw.tyre.patchPoints" value="8"/>       
<param key="btw.tyre.Calpha" value="150000"/>       
<param key="btw.tyre.Cgamma" value="10000"/>        
<param key="btw.tyre.Cs" value="300000"/>           
<param key="btw.tyre.muX" value="0.8"/>             
<param key="btw.tyre.muY" value="0.8"/>             
<param key="btw.tyre.camber" value="0"/>            
<param key="btw.seat.x" value="3.2"/>               
<param key="btw.seat.y" value="0.5"/>               
<param key="btw.seat.h" value="0.3"/>               
<param key="btw.seat.mass" value="10"/>             
<param key="btw.seat.kx" value="33700"/>            
<param key="btw.seat.ky" value="33700"/>            
<param key="btw.seat.kz" value="67400"/>            
<param key="btw.seat.cx" value="421"/>              
<param key="btw.seat.cy" value="421"/>              
<param key="btw.seat.cz" value="734"/>              
<param key="btw.occupant.mass" value="80"/>         
<param key="btw.occupant.kx" value="33750"/>        
<param key="btw.occupant.ky" value="33750"/>        
<param key="btw.occupant.kz" value="67500"/>        
<param key="btw.occupant.cx" value="321"/>          
<param key="btw.occupant.cy" value="321"/>          
<param key="btw.occupant.cz" value="528"/>          
<param key="btw.spath" value="1"/>                  
<param key="btw.spath.aMin" value="0.0025"/>        
<param key="btw.spath.aMax" value="0.005"/>         
<param key="btw.spath.lMin" value="6.65"/>          
<param key="btw.spath.lMax" value="10"/>            
<param key="btw.aero.area" value="7.5"/>            
<param key="btw.wind.psi" value="0 10 20 30 45 60 75 90 105 120 135 150 165 180"/>  
<param key="btw.aero.CD" value="0.6 0.7 0.8 0.75 0.6 0.4 0.2 0 -0.2 -0.35 -0.45 -0.5 -0.5 -0.5"/>
<param key="btw.aero.CS" value="0 0.9 1.8 2.65 3.75 4.5 4.9 5.0 4.85 4.4 3.7 2.7 1.4 0"/>
<param key="btw.aero.CL" value="0.3 0.45 0.6 0.75 0.95 1.1 1.2 1.25 1.2 1.1 0.95 0.7 0.45 0.3"/>
<param key="btw.aero.CR" value="0 0.45 0.9 1.33 1.88 2.25 2.45 2.5 2.43 2.2 1.85 1.35 0.7 0"/>
<param key="btw.aero.CP" value="-0.1 -0.2 -0.3 -0.3 -0.35 -0.4 -0.42 -0.45 -0.4 -0.3 -0.2 -0.05 0.05 0.1"/>
<param key="btw.aero.CY" value="0 -0.3 -0.55 -0.7 -0.8 -0.6 -0.3 0 0.3 0.6 0.8 0.7 0.4 0"/>
</vType>
</routes>
