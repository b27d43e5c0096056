<!-- expect 4: ExampleOutput 'stage/tissue' field 'value': '1e-3x' is not a number -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <Node name="stage"><ExampleOutput name="tissue" value="1e-3x"/></Node>
</Scene>
