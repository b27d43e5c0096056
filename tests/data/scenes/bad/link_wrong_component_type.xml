<!-- expect 5: link @a names /a (ExampleOutput), which is not a MeshProvider -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="a"/>
  <MechanicalState name="state" mesh="@a"/>
</Scene>
