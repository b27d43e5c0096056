<!-- expect 3: field 'value': value -0.5 out of range: must be >= 0 -->
<Scene><RequiredPlugin name="sutura_example"/>
  <ExampleOutput value="-0.5"/>
</Scene>
