<?xml version="1.0" encoding="UTF-8"?>
<!-- The paper's bridge: a representative spine model of the Jinyu Highway
     Bridge, an unsymmetrical hybrid cable-stayed bridge with a box girder, two
     towers and two cable planes, spans 80 + 208 + 716 + 70 + 2 x 65 m = 1204 m
     from north to south (paper §4.1, Fig. 6).  Its real FE model is not
     public: every value below is an assumption derived from first principles
     for a closed box of the stated size, or a typical design value, as
     docs/bridge.md ("The Jinyu model") derives and cites one by one.
     Axes: x along the deck from the north abutment, y to the left of the
     traffic, z up; the girder spine is the shear centre at z = 0.
     `btwsim modes configs/bridges/jinyu.xml` writes its modes. -->
<bridge name="Jinyu" description="hybrid cable-stayed, 80+208+716+70+2x65 m, spine model">
  <!-- One carriageway of two 3.75 m lanes right of the centre line (y < 0):
       1 m half median + 0.5 m marginal strip; lane 1 (fast) centre at
       -(1 + 0.5 + 1.875) m, lane 0 (slow) at -(1 + 0.5 + 3.75 + 1.875) m. -->
  <!-- surfaceHeight: the running surface (top of the 3.5 m box) taken
       1.75 m above the spine, which stands for the shear centre of the
       closed box at about mid-depth. -->
  <deck edge="bridge" start="0" length="1204" laneWidth="3.75" surfaceHeight="1.75"
        net="../../sumo_scenarios/jinyu/jinyu.net.xml">
    <lane index="0" offset="-7.125"/>
    <lane index="1" offset="-3.375"/>
  </deck>
  <cableStayed spans="80 208 716 70 65 65" mainSpan="3" cablePlanes="28"
               elementLength="2" towerBearing="0 1e10 1e10 1e11 0 0">
    <!-- Steel box girder (main span and north side spans, up to 10 m past
         the south tower): 30 m wide, 3.5 m deep; orthotropic top plate
         30 mm equivalent (16 mm plate + smeared U-ribs), bottom 22 mm over
         24 m, four 16 mm webs.  A, Iy (vertical bending), Iz (lateral), J
         (Bredt, one cell) computed for that section; mass = steel x 1.2
         (diaphragms, details) + 70 mm asphalt on 26 m + 1 t/m barriers;
         massInertia summed over the same parts (docs/bridge.md). -->
    <section from="0" to="1014" E="2.06e11" G="7.9e10" A="1.65" Iy="4.35" Iz="120" J="14"
             mass="2.1e4" massInertia="1.65e6" Ay="0.22" Az="0.22"
             source="assumed closed steel box 30 x 3.5 m; see docs/bridge.md"/>
    <!-- Prestressed concrete box (C50) in the south side spans, the hybrid
         girder's counterweight: 30 m wide, 3.5 m deep, 14 m2. -->
    <section from="1014" to="1204" E="3.45e10" G="1.48e10" A="14" Iy="25" Iz="900" J="60"
             mass="4.2e4" massInertia="3.6e6" Ay="4" Az="4"
             source="assumed PC box 30 x 3.5 m, C50 (JTG 3362-2018 E = 34.5 GPa)"/>
    <!-- H-shaped concrete towers, legs in the cable planes: 160 m above the
         deck (0.22 x main span), 45 m below; hollow leg 8 m (along x) x 6 m,
         1 m walls.  Local axes of a leg: Iy = longitudinal bending, Iz =
         lateral bending. -->
    <tower height="160" below="45" E="3.45e10" G="1.48e10" A="24" Iy="184" Iz="112" J="204"
           mass="6.24e4" massInertia="7.7e5" Ay="8" Az="8"
           source="assumed hollow leg 8 x 6 m, 1 m walls, C50"/>
    <!-- Cross beams under the deck and at the top: box 6 m x 5 m, 0.8 m walls. -->
    <crossBeam E="3.45e10" G="1.48e10" A="15" Iy="48" Iz="66" J="81" mass="3.9e4"
               massInertia="4.5e5" Ay="5" Az="5"/>
    <!-- 22 stays per tower, side and plane (176 in all); 16 m on the steel
         deck, denser in the short back spans (fitted by the generator);
         2.5 m apart on the tower.  Parallel 7 mm wires, E = 195 GPa, dead-load
         stress 500 MPa (0.3 f_pu of 1670 MPa wire; design limit 0.4 f_pu),
         sheath and fittings +15 % mass. -->
    <cables perSide="22" spacing="16" towerSpacing="2.5" firstOffset="16"
            E="1.95e11" stress="5.0e8" density="7850" massFactor="1.15"
            source="PWS stays; JTG/T 3365-01-2020 allowable 0.4 f_pu"/>
  </cableStayed>
  <fe mass="consistent" beam="euler-bernoulli" solver="sparse" modes="100"/>
  <!-- Steel cable-stayed bridges: 0.5 % of critical in every mode
       (EN 1991-1-4 Table F.2: steel box girder 0.02 log. decrement ~ 0.3 %;
       usual design value 0.5 %). -->
  <damping ratio="0.005"/>
  <!-- Deck aerodynamics (src/wind, docs/wind.md "The Jinyu deck"): the 30 x 3.5 m
       streamlined steel box taken as representative values for such a box:
       drag on the depth D, lift and moment on the width B, slopes per rad;
       flutter derivatives of Theodorsen's flat plate, which streamlined boxes
       follow closely in H1*, H3*, A1*, A2*, A3* (Larsen 1993, Great Belt East);
       Sears' admittance; self-excited forces by rational-function approximation. -->
  <aero B="30" D="3.5" CD="0.6" CL="-0.1" CM="0.01" dCD="0" dCL="4.5" dCM="1.1"
        admittance="sears" selfExcited="rfa" lags="2"
        source="representative streamlined box (docs/wind.md); not measured for Jinyu">
    <flutter theodorsen="true"/>
  </aero>
</bridge>
