<!-- expect 4: 'quadradic' is not one of linear|quadratic (did you mean quadratic?) -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput mode="quadradic"/>
</Scene>
