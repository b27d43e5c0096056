<!-- expect 4: include cycle: -->
<Scene>
  <Node name="x"/>
  <Include file="include_cycle_a.xml"/>
</Scene>
