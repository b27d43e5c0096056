<!-- expect 4: field 'direction': expected 3 numbers, got 2 -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput direction="1 0"/>
</Scene>
