<!-- expect 5: no region 'zmn' in the mesh (did you mean zmin -->
<Scene>
  <BoxGenerator name="block" size="0.04 0.04 0.04" divisions="2 2 2"/>
  <Node name="gravity">
    <FixedConstraint mesh="@/block" region="zmn"/>
    <NeoHookean mesh="@/block" youngModulus="3000" poissonRatio="0.45"/>
    <MechanicalState name="state" mesh="@/block"/>
    <KinsolSolver/>
  </Node>
</Scene>
