<!-- expect 4: element 2: '2.5' is not an integer -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput indices="0 1 2.5"/>
</Scene>
