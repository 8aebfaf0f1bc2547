<scene version="3.0.0">
  <integrator type="moment"><integrator type="path"><integer name="max_depth" value="3"/></integrator></integrator>
  <sensor type="perspective"><float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, 3, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="32"/></film></sensor>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform><bsdf type="diffuse"/></shape>
  <emitter type="projector"><float name="scale" value="4"/><float name="fov" value="50"/><string name="fov_axis" value="y"/>
    <texture type="checkerboard" name="irradiance"><float name="uvscale" value="4"/></texture>
    <transform name="to_world"><lookat origin="0, 2, 0.5" target="0, 0, 0" up="0, 0, 1"/></transform></emitter>
</scene>
