<!-- expect 3: MechanicalState 'state' field 'mesh': missing required field 'mesh' -->
<Scene>
  <MechanicalState name="state"/>
</Scene>
