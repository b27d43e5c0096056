<!-- expect 3: may not contain -->
<Scene>
  <Node name="left.side"/>
</Scene>
