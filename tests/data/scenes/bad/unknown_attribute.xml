<!-- expect 5: unknown field 'valeu' (did you mean value?) -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="out"
                 valeu="1"/>
</Scene>
