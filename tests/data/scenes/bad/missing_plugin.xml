<!-- expect 3: plugin 'no_such_plugin' not found -->
<Scene>
  <RequiredPlugin name="no_such_plugin"/>
</Scene>
