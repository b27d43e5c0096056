<!-- A scene that uses an external component library (tests/plugins/example). -->
<Scene>
  <RequiredPlugin name="sutura_example"/>
  <ExampleOutput name="out" value="2" mode="linear" repeat="2" direction="0 0 1" indices="0 1 2"/>
  <Node name="stage">
    <ExampleOutput name="copy" value="@/out.value" other="@/out"/>
  </Node>
</Scene>
