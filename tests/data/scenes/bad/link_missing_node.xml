<!-- expect 3: link @/nowhere/box: no node 'nowhere' in the root node -->
<Scene>
  <MechanicalState name="state" mesh="@/nowhere/box"/>
</Scene>
