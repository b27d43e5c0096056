<?xml version="1.0"?>
<!--
  Peer-benchmark case (bench/peers/README.md): the breast body of the paper scenes without
  incisions (cap.geo: sphere R = 90 mm centred 20 mm behind the trunk plane, kept in front of
  it), its base fixed to the chest, hanging in gravity. The same tissue, skin and density as
  the paper scenes. One stage, solved from the rest shape. The mesh comes from cap.geo:
    gmsh -3 -setnumber h 0.0064 -format msh41 -o cap.msh cap.geo
    sutura run cap.xml --set cap.file=/path/to/cap.msh
  Coordinates: x lateral, y anterior (out of the chest), z up; trunk plane y = 0.
-->
<Scene>
  <GmshLoader name="cap" file="cap.msh"/>
  <Node name="gravity">
    <!-- E = 3 kPa, nu = 0.45: mu = 1034 Pa, lambda = 9310 Pa (docs/materials.md). -->
    <NeoHookean name="tissue" mesh="@/cap" youngModulus="3000" poissonRatio="0.45"/>
    <!-- E = 56 kPa, thickness 1.55 mm, nu = 0.5: mu_s = 28.9 N/m, lambda_s = 57.9 N/m. -->
    <SkinMembrane name="skin" mesh="@/cap" region="skin" youngModulus="56e3" thickness="1.55e-3" poissonRatio="0.5"/>
    <Gravity name="gravity" mesh="@/cap" density="1000" acceleration="0 0 -9.81"/>
    <FixedConstraint name="base" mesh="@/cap" region="base"/>
    <MechanicalState name="state" mesh="@/cap"/>
    <!-- The trust region, as the paper scenes' gravity stage: the compressed skin at the lower rim
         makes the Hessian indefinite (docs/studies/speed.md, "Trust region"). -->
    <KinsolSolver name="solver" strategy="trustregion"/>
  </Node>
  <MetricsExporter name="metrics"/>
  <VtuExporter name="vtu" state="@/gravity/state"/>
</Scene>
