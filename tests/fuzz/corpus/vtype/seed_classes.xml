<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's three vehicle classes (§3.2) as SUMO vTypes.
     Lengths are whole CA cells of 7.5 m; minGap 0 because the CA's gap is
     counted in empty cells; maxSpeed 37.5 m/s = v_max 5 cells/s = 135 km/h
     for every class, as in the paper's CA.  carFollowModel Krauss: SUMO's
     model is switched off for controlled vehicles (speed mode 32), and
     Debian's KraussOrig1 aborts on an assertion when a gap goes negative.
     laneChangeModel DK2008: SUMO never changes lanes itself (btwsim moves
     lane changers, lane-change mode 0), but it still evaluates its model
     every step; the simplest one costs 15 % less traffic time, same results.
     Dynamic properties are <param key="btw.*">, documented in vtypes/README. -->
<routes>
    <vType id="heavy_truck" vClass="truck" length="15" minGap="0" maxSpeed="37.5"
           accel="7.5" decel="37.5" emergencyDecel="37.5" sigma="0" carFollowModel="Krauss" laneChangeModel="DK2008"
           color="1,0,0">
        <param key="btw.class" value="v1"/>
        <param key="btw.cells" value="2"/>
        <!-- Dynamic model: the 24-DOF truck (Table 1; keys, units, sources in vtypes/README) -->
        <param key="btw.model" value="truck24"/>
        <param key="btw.body.mass" value="26745"/>          <!-- kg, Table 1 m_t -->
        <param key="btw.body.Iroll" value="61496"/>         <!-- kg·m², Table 1 I_xt -->
        <param key="btw.body.Ipitch" value="172160"/>       <!-- kg·m², Table 1 I_zt -->
        <param key="btw.body.Iyaw" value="61496"/>          <!-- kg·m², Table 1 I_yt -->
        <param key="btw.body.hcg" value="1.5"/>             <!-- m, assumed -->
        <param key="btw.geom.l1" value="3.73"/>             <!-- m, Table 1 -->
        <param key="btw.geom.l2" value="1.12"/>             <!-- m, Table 1 -->
        <param key="btw.geom.s1" value="2.4"/>              <!-- m, Table 1 s_l -->
        <param key="btw.geom.s2" value="2.4"/>              <!-- m, Table 1 s_l -->
        <param key="btw.axle1.mass" value="710"/>           <!-- kg, Table 1 m_a1, m_a2 -->
        <param key="btw.axle2.mass" value="800"/>           <!-- kg, Table 1 m_a3, m_a4 -->
        <param key="btw.susp1.kx" value="102302"/>          <!-- N/m, Table 1 -->
        <param key="btw.susp1.ky" value="102302"/>          <!-- N/m, Table 1 -->
        <param key="btw.susp1.kz" value="242604"/>          <!-- N/m, Table 1 -->
        <param key="btw.susp1.cx" value="1690"/>            <!-- N·s/m, Table 1 -->
        <param key="btw.susp1.cy" value="1690"/>            <!-- N·s/m, Table 1 -->
        <param key="btw.susp1.cz" value="2190"/>            <!-- N·s/m, Table 1 -->
        <param key="btw.susp2.kx" value="1003031"/>         <!-- N/m, Table 1 -->
        <param key="btw.susp2.ky" value="1003031"/>         <!-- N/m, Table 1 -->
        <param key="btw.susp2.kz" value="1903172"/>         <!-- N/m, Table 1 -->
        <param key="btw.susp2.cx" value="5869"/>            <!-- N·s/m, Table 1 -->
        <param key="btw.susp2.cy" value="5869"/>            <!-- N·s/m, Table 1 -->
        <param key="btw.susp2.cz" value="7882"/>            <!-- N·s/m, Table 1 -->
        <param key="btw.tyre.kx" value="276770"/>           <!-- N/m, assumed = radial -->
        <param key="btw.tyre.ky" value="276770"/>           <!-- N/m, assumed = radial -->
        <param key="btw.tyre.kz" value="276770"/>           <!-- N/m, Table 1 -->
        <param key="btw.tyre.cx" value="1990"/>             <!-- N·s/m, assumed = radial -->
        <param key="btw.tyre.cy" value="1990"/>             <!-- N·s/m, assumed = radial -->
        <param key="btw.tyre.cz" value="1990"/>             <!-- N·s/m, Table 1 -->
        <param key="btw.tyre.radius" value="0.52"/>         <!-- m, assumed (11R22.5) -->
        <param key="btw.tyre.patchLength" value="0.345"/>   <!-- m, Table 1 -->
        <param key="btw.tyre.patchWidth" value="0.24"/>     <!-- m, Table 1 -->
        <param key="btw.tyre.patchPoints" value="8"/>       <!-- 1, numerical -->
        <param key="btw.tyre.Calpha" value="150000"/>       <!-- N/rad, assumed -->
        <param key="btw.tyre.Cgamma" value="10000"/>        <!-- N/rad, assumed -->
        <param key="btw.tyre.Cs" value="300000"/>           <!-- N, assumed -->
        <param key="btw.tyre.muX" value="0.8"/>             <!-- 1, assumed -->
        <param key="btw.tyre.muY" value="0.8"/>             <!-- 1, assumed -->
        <param key="btw.tyre.camber" value="0"/>            <!-- rad, assumed -->
        <param key="btw.seat.x" value="3.2"/>               <!-- m, assumed -->
        <param key="btw.seat.y" value="0.5"/>               <!-- m, assumed (left-hand drive) -->
        <param key="btw.seat.h" value="0.3"/>               <!-- m, assumed (h_1) -->
        <param key="btw.seat.mass" value="10"/>             <!-- kg, Table 1 m_ss -->
        <param key="btw.seat.kx" value="33700"/>            <!-- N/m, Table 1 -->
        <param key="btw.seat.ky" value="33700"/>            <!-- N/m, Table 1 -->
        <param key="btw.seat.kz" value="67400"/>            <!-- N/m, Table 1 -->
        <param key="btw.seat.cx" value="421"/>              <!-- N·s/m, Table 1 -->
        <param key="btw.seat.cy" value="421"/>              <!-- N·s/m, Table 1 -->
        <param key="btw.seat.cz" value="734"/>              <!-- N·s/m, Table 1 -->
        <param key="btw.occupant.mass" value="80"/>         <!-- kg, Table 1 m_su -->
        <param key="btw.occupant.kx" value="33750"/>        <!-- N/m, Table 1 -->
        <param key="btw.occupant.ky" value="33750"/>        <!-- N/m, Table 1 -->
        <param key="btw.occupant.kz" value="67500"/>        <!-- N/m, Table 1 -->
        <param key="btw.occupant.cx" value="321"/>          <!-- N·s/m, Table 1 -->
        <param key="btw.occupant.cy" value="321"/>          <!-- N·s/m, Table 1 -->
        <param key="btw.occupant.cz" value="528"/>          <!-- N·s/m, Table 1 -->
        <param key="btw.spath" value="1"/>                  <!-- on, Eq. 5 -->
        <param key="btw.spath.aMin" value="0.0025"/>        <!-- m, paper §2.2 -->
        <param key="btw.spath.aMax" value="0.005"/>         <!-- m, paper §2.2 -->
        <param key="btw.spath.lMin" value="6.65"/>          <!-- m, paper §2.2 -->
        <param key="btw.spath.lMax" value="10"/>            <!-- m, paper §2.2 -->
        <param key="btw.aero.area" value="7.5"/>            <!-- m², assumed -->
        <!-- Wind (Eqs. 18-19): curves against the yaw angle psi of the relative wind, on A and h_v, about the body reference point; shapes after Baker (1991) / Chen & Cai (2004), magnitudes assumed (vtypes/README, docs/wind.md) -->
        <param key="btw.wind.psi" value="0 10 20 30 45 60 75 90 105 120 135 150 165 180"/>  <!-- deg -->
        <param key="btw.aero.CD" value="0.6 0.7 0.8 0.75 0.6 0.4 0.2 0 -0.2 -0.35 -0.45 -0.5 -0.5 -0.5"/>
        <param key="btw.aero.CS" value="0 0.9 1.8 2.65 3.75 4.5 4.9 5.0 4.85 4.4 3.7 2.7 1.4 0"/>
        <param key="btw.aero.CL" value="0.3 0.45 0.6 0.75 0.95 1.1 1.2 1.25 1.2 1.1 0.95 0.7 0.45 0.3"/>
        <param key="btw.aero.CR" value="0 0.45 0.9 1.33 1.88 2.25 2.45 2.5 2.43 2.2 1.85 1.35 0.7 0"/>
        <param key="btw.aero.CP" value="-0.1 -0.2 -0.3 -0.3 -0.35 -0.4 -0.42 -0.45 -0.4 -0.3 -0.2 -0.05 0.05 0.1"/>
        <param key="btw.aero.CY" value="0 -0.3 -0.55 -0.7 -0.8 -0.6 -0.3 0 0.3 0.6 0.8 0.7 0.4 0"/>
    </vType>
    <vType id="light_truck" vClass="bus" length="15" minGap="0" maxSpeed="37.5"
           accel="7.5" decel="37.5" emergencyDecel="37.5" sigma="0" carFollowModel="Krauss" laneChangeModel="DK2008"
           color="0,0,1">
        <param key="btw.class" value="v2"/>
        <param key="btw.cells" value="2"/>
        <!-- Dynamic model: the single-mass 3-D vehicle (Table 2; see vtypes/README) -->
        <param key="btw.model" value="mass3"/>
        <param key="btw.body.mass" value="4870"/>           <!-- kg, Table 2 -->
        <param key="btw.susp.kx" value="500000"/>           <!-- N/m, Table 2 -->
        <param key="btw.susp.ky" value="500000"/>           <!-- N/m, Table 2 -->
        <param key="btw.susp.kz" value="500000"/>           <!-- N/m, Table 2 -->
        <param key="btw.susp.cx" value="20000"/>             <!-- N·s/m, Table 2 -->
        <param key="btw.susp.cy" value="20000"/>             <!-- N·s/m, Table 2 -->
        <param key="btw.susp.cz" value="20000"/>             <!-- N·s/m, Table 2 -->
        <param key="btw.body.hcg" value="1.2"/>             <!-- m, assumed -->
        <param key="btw.aero.area" value="6.0"/>            <!-- m², assumed -->
        <!-- Wind (Eqs. 18-19): curves against the yaw angle psi of the relative wind, on A and h_v, about the body reference point; shapes after Baker (1991) / Chen & Cai (2004), magnitudes assumed (vtypes/README, docs/wind.md) -->
        <param key="btw.wind.psi" value="0 10 20 30 45 60 75 90 105 120 135 150 165 180"/>  <!-- deg -->
        <param key="btw.aero.CD" value="0.55 0.62 0.7 0.68 0.55 0.38 0.18 0 -0.18 -0.32 -0.42 -0.45 -0.45 -0.45"/>
        <param key="btw.aero.CS" value="0 0.99 1.98 2.92 4.13 4.95 5.39 5.5 5.34 4.84 4.07 2.97 1.54 0"/>
        <param key="btw.aero.CL" value="0.2 0.3 0.45 0.6 0.8 0.95 1.05 1.1 1.05 0.95 0.8 0.6 0.35 0.2"/>
        <param key="btw.aero.CR" value="0 0.42 0.83 1.22 1.73 2.08 2.26 2.31 2.24 2.03 1.71 1.25 0.65 0"/>
        <param key="btw.aero.CP" value="-0.08 -0.16 -0.24 -0.24 -0.28 -0.32 -0.34 -0.36 -0.32 -0.24 -0.16 -0.04 0.04 0.08"/>
        <param key="btw.aero.CY" value="0 -0.35 -0.6 -0.75 -0.85 -0.65 -0.3 0 0.3 0.65 0.85 0.75 0.45 0"/>
        <param key="btw.spath" value="0"/>                  <!-- off: the paper's truck tyres only -->
        <param key="btw.spath.aMin" value="0.0025"/>        <!-- m, paper §2.2 -->
        <param key="btw.spath.aMax" value="0.005"/>         <!-- m, paper §2.2 -->
        <param key="btw.spath.lMin" value="6.65"/>          <!-- m, paper §2.2 -->
        <param key="btw.spath.lMax" value="10"/>            <!-- m, paper §2.2 -->
    </vType>
    <vType id="sedan" vClass="passenger" length="7.5" minGap="0" maxSpeed="37.5"
           accel="7.5" decel="37.5" emergencyDecel="37.5" sigma="0" carFollowModel="Krauss" laneChangeModel="DK2008"
           color="0,0.6,0">
        <param key="btw.class" value="v3"/>
        <param key="btw.cells" value="1"/>
        <!-- Dynamic model: the single-mass 3-D vehicle (Table 2; see vtypes/README) -->
        <param key="btw.model" value="mass3"/>
        <param key="btw.body.mass" value="1611"/>           <!-- kg, Table 2 -->
        <param key="btw.susp.kx" value="434920"/>           <!-- N/m, Table 2 -->
        <param key="btw.susp.ky" value="434920"/>           <!-- N/m, Table 2 -->
        <param key="btw.susp.kz" value="434920"/>           <!-- N/m, Table 2 -->
        <param key="btw.susp.cx" value="5820"/>             <!-- N·s/m, Table 2 -->
        <param key="btw.susp.cy" value="5820"/>             <!-- N·s/m, Table 2 -->
        <param key="btw.susp.cz" value="5820"/>             <!-- N·s/m, Table 2 -->
        <param key="btw.body.hcg" value="0.55"/>             <!-- m, assumed -->
        <param key="btw.aero.area" value="2.2"/>            <!-- m², assumed -->
        <!-- Wind (Eqs. 18-19): curves against the yaw angle psi of the relative wind, on A and h_v, about the body reference point; shapes after Baker (1991) / Chen & Cai (2004), magnitudes assumed (vtypes/README, docs/wind.md) -->
        <param key="btw.wind.psi" value="0 10 20 30 45 60 75 90 105 120 135 150 165 180"/>  <!-- deg -->
        <param key="btw.aero.CD" value="0.32 0.36 0.42 0.46 0.45 0.35 0.18 0 -0.18 -0.3 -0.36 -0.34 -0.3 -0.28"/>
        <param key="btw.aero.CS" value="0 0.4 0.79 1.17 1.65 1.98 2.16 2.2 2.13 1.94 1.63 1.19 0.62 0"/>
        <param key="btw.aero.CL" value="0.1 0.15 0.25 0.35 0.5 0.6 0.65 0.65 0.6 0.5 0.4 0.25 0.15 0.1"/>
        <param key="btw.aero.CR" value="0 0.12 0.24 0.35 0.5 0.59 0.65 0.66 0.64 0.58 0.49 0.36 0.19 0"/>
        <param key="btw.aero.CP" value="-0.05 -0.08 -0.12 -0.15 -0.18 -0.2 -0.2 -0.2 -0.18 -0.15 -0.1 -0.05 0 0.05"/>
        <param key="btw.aero.CY" value="0 -0.2 -0.35 -0.45 -0.5 -0.4 -0.2 0 0.2 0.4 0.5 0.45 0.25 0"/>
        <param key="btw.spath" value="0"/>                  <!-- off: the paper's truck tyres only -->
        <param key="btw.spath.aMin" value="0.0025"/>        <!-- m, paper §2.2 -->
        <param key="btw.spath.aMax" value="0.005"/>         <!-- m, paper §2.2 -->
        <param key="btw.spath.lMin" value="6.65"/>          <!-- m, paper §2.2 -->
        <param key="btw.spath.lMax" value="10"/>            <!-- m, paper §2.2 -->
    </vType>
</routes>
