<!-- expect 8: 14 of its 154 triangles inside the body -->
<!-- A skin classified over Boundary{} of two fragment volumes (tests/data/meshes/bad/
     interior_skin.geo): the membrane would act on the face between them. -->
<Scene>
  <GmshLoader name="mesh" file="../../meshes/regions/interior_skin.msh"/>
  <Node name="stage">
    <NeoHookean name="tissue" mesh="@/mesh" youngModulus="3000" poissonRatio="0.45"/>
    <SkinMembrane name="skin" mesh="@/mesh" region="skin" youngModulus="56e3" thickness="1.55e-3" poissonRatio="0.5"/>
    <MechanicalState name="state" mesh="@/mesh"/>
    <KinsolSolver name="solver"/>
  </Node>
</Scene>
