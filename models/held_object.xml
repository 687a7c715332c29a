<!-- Default held object: none (a marker site only; MuJoCo rejects an empty include).
     Scenes write their own held_object.xml next to a copy of fr3.xml. -->
<mujoco>
  <site name="held_marker" size="0.002" group="5"/>
</mujoco>
