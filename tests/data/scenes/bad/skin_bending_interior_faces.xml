<!-- expect 8: 14 of its 154 triangles inside the body -->
<!-- Skin bending on a skin classified over Boundary{} of two fragment volumes (tests/data/meshes/
     bad/interior_skin.geo): hinges inside the body are a meshing error, as the membrane's are. -->
<Scene>
  <GmshLoader name="mesh" file="../../meshes/regions/interior_skin.msh"/>
  <Node name="stage">
    <NeoHookean name="tissue" mesh="@/mesh" youngModulus="3000" poissonRatio="0.45"/>
    <SkinBending name="bending" mesh="@/mesh" region="skin"/>
    <MechanicalState name="state" mesh="@/mesh"/>
    <KinsolSolver name="solver"/>
  </Node>
</Scene>
