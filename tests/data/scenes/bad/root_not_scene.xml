<!-- expect 2: the root element must be <Scene>, not <Scenes> -->
<Scenes>
</Scenes>
