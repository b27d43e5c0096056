<!-- expect 4: 'yes' is not a boolean -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput converge="yes"/>
</Scene>
