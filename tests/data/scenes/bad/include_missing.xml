<!-- expect 3: included file -->
<Scene>
  <Include file="no_such_file.xml"/>
</Scene>
