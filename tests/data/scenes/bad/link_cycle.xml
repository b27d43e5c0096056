<!-- expect 4: field links form a cycle -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="a" value="@b.value"/>
  <ExampleOutput name="b" value="@a.value"/>
</Scene>
