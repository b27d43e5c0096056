<!-- expect 4: unknown component <MechanicalStat> (did you mean MechanicalState -->
<Scene>
  <Node name="stage">
    <MechanicalStat mesh="@/box"/>
  </Node>
</Scene>
