<!-- expect 5: type mismatch: this field is a number, but ExampleOutput 'a' field 'mode' is a one of linear|quadratic -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="a"/>
  <ExampleOutput name="b" value="@a.mode"/>
</Scene>
