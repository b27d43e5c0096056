<!-- expect 3: include cycle: -->
<Scene>
  <Include file="include_cycle_b.xml"/>
</Scene>
