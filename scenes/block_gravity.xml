<?xml version="1.0"?>
<!--
  Validation scene: a soft block, 4 cm a side, fixed at its base and sagging under its own weight. Small (64
  nodes, 162 tetrahedra) so that it runs in well under a second; the quick regression test of
  the whole chain (mesh generator, energy terms, constraints, KINSOL, exporters).
  Coordinates (docs/notation.md §1): z up. The base (z = 0) is fixed; gravity pulls along -z.
-->
<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="3 3 3"/>

  <Node name="gravity">
    <!-- Breast tissue defaults: E = 3.0 kPa (in vivo aspiration, docs/materials.md), nu = 0.45 (assumption). -->
    <NeoHookean name="tissue" mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <!-- rho = 1000 kg/m^3 (mammaplasty specimens, docs/materials.md); standing: a_g = -9.81 z. -->
    <Gravity name="weight" mesh="@/block" density="1000" acceleration="0 0 -9.81"/>
    <FixedConstraint name="base" mesh="@/block" region="zmin"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver name="solver"/>
  </Node>

  <!-- Outputs: gravity.vtu (+ gravity_skin.vtu of the top face), two pictures, metrics.json.
       The probes name box regions: a top corner as the "apex", two top edges as "curves". -->
  <VtuExporter name="vtu" state="@/gravity/state" skinRegion="zmax"/>
  <SvgViewExporter name="pictures" state="@/gravity/state" curves="xmin_zmax ymin_zmax"/>
  <MetricsExporter name="metrics" apexRegion="xmax_ymax_zmax" curves="xmin_zmax ymin_zmax" skinRegion="boundary"/>
</Scene>
