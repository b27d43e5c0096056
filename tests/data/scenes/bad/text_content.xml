<!-- expect 4: unexpected text 'mu = 1000' -->
<Scene>
  <Node name="stage">
    mu = 1000
  </Node>
</Scene>
