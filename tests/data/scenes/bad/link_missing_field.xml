<!-- expect 5: has no field 'valeu' (did you mean value?) -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="a" value="1"/>
  <ExampleOutput name="b" value="@a.valeu"/>
</Scene>
