<!-- expect 3: XML error -->
<Scene>
  <RequiredPlugin name="sutura_example">
</Scene>
