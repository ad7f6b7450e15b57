<?xml version="1.0" encoding="UTF-8"?>
<!-- A simply supported girder: 40 m span, a steel-concrete composite deck of
     one carriageway.  Analytic check: f_n = (n pi/L)^2 sqrt(EI/m) / (2 pi);
     with EI = 2.06e11 x 0.5 and m = 1.2e4 kg/m, f_1 = 2.86 Hz. -->
<bridge name="simply supported beam" description="40 m simply supported girder">
  <deck edge="bridge" start="0" length="40" laneWidth="3.75">
    <lane index="0" offset="-1.875"/>
    <lane index="1" offset="1.875"/>
  </deck>
  <girder spans="40" elementsPerSpan="100" E="2.06e11" G="7.9e10" A="0.8" Iy="0.5" Iz="12"
          J="1.2" mass="1.2e4" massInertia="1.5e5"/>
  <fe mass="consistent" solver="dense" modes="20"/>
  <damping ratio="0.01"/>
</bridge>
