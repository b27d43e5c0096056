<!-- expect 5: link @statte: no component or node 'statte' in node /stage (did you mean state -->
<Scene>
  <Node name="stage">
    <MechanicalState name="state" mesh="@state"/>
    <MechanicalState name="other" mesh="@statte"/>
  </Node>
</Scene>
