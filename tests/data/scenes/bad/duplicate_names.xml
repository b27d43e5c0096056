<!-- expect 5: duplicate name 'stage' in the root node -->
<Scene>
  <Node name="stage"/>
  <Node name="other"/>
  <Node name="stage"/>
</Scene>
