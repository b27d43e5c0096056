<?xml version="1.0"?>
<!-- The top face of a 4 cm block is prescribed 8 cm down, through its fixed base: the start,
     projected onto the constraints, inverts elements. The run must say so and exit 3, with
     the (inverted) state still written and marked, never crash or write a NaN. -->
<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="2 2 2"/>
  <Node name="squash">
    <NeoHookean mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <FixedConstraint name="base" mesh="@/block" region="zmin"/>
    <FixedConstraint name="top" mesh="@/block" region="zmax" displacement="0 0 -0.08"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver name="solver"/>
  </Node>
  <VtuExporter state="@/squash/state"/>
</Scene>
