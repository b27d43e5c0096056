<!-- A run whose "solver" does not converge: exit code 3, results still written. -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="out" value="1" converge="false"/>
</Scene>
