<!-- <Include> splices the content of another scene's <Scene> where it stands. -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <Node name="stage">
    <Include file="include_part.xml"/>
    <ExampleOutput name="user" value="@part.value"/>
  </Node>
</Scene>
