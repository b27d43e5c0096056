<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="part" value="0.25"/>
</Scene>
