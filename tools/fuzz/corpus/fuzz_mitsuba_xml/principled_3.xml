<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="5"/><boolean name="hide_emitters" value="true"/></integrator>
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 3, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/></film></sensor>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
    <bsdf type="principled"><rgb name="base_color" value="0.8, 0.3, 0.2"/><float name="metallic" value="0.3"/>
      <float name="roughness" value="0.4"/><float name="clearcoat" value="0.5"/><float name="sheen" value="0.2"/></bsdf></shape>
  <shape type="sphere"><float name="radius" value="0.5"/>
    <bsdf type="principled"><float name="spec_trans" value="0.8"/><float name="eta" value="1.4"/>
      <texture type="checkerboard" name="roughness"><float name="uvscale" value="4"/></texture></bsdf></shape>
  <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>
</scene>
