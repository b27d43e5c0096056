<!-- `sutura check` on a box whose regions go wrong on purpose (tests/data/meshes/bad/
     region_shapes.geo): the report names each problem (tests/cli.cmake). -->
<Scene>
  <GmshLoader name="mesh" file="../meshes/regions/region_shapes.msh"/>
  <Node name="stage">
    <NeoHookean name="tissue" mesh="@/mesh" youngModulus="3000" poissonRatio="0.45"/>
    <FixedConstraint name="base" mesh="@/mesh" region="bottom"/>
    <!-- "top" is meant to lie on z = 1, but one corner of the mesh is 1 mm above it. -->
    <PlaneConstraint name="lid" mesh="@/mesh" region="top" point="0 0 1" normal="0 0 1"/>
    <MechanicalState name="state" mesh="@/mesh"/>
    <KinsolSolver name="solver"/>
  </Node>
</Scene>
