<scene version="3.0.0">
<integrator type="volpath"><integer name="max_depth" value="6"/></integrator>
<sensor type="perspective"><float name="fov" value="45"/>
  <transform name="to_world"><lookat origin="0, -6, 4" target="0, 0, 0.5" up="0, 0, 1"/></transform>
  <film type="hdrfilm"><integer name="width" value="160"/><integer name="height" value="120"/></film></sensor>
<bsdf type="plastic" id="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.3, 0.2"/></bsdf>
<bsdf type="roughconductor" id="metal"><float name="alpha_u" value="0.1"/><float name="alpha_v" value="0.35"/></bsdf>
<bsdf type="dielectric" id="glass"/>
<shape type="rectangle"><transform name="to_world"><scale value="5"/></transform><bsdf type="diffuse"/></shape>
<emitter type="point"><point name="position" x="1" y="-2" z="5"/><rgb name="intensity" value="30"/></emitter>
<emitter type="constant"><rgb name="radiance" value="0.3"/></emitter>
<medium type="homogeneous" id="fog"><float name="sigma_t" value="6"/><rgb name="albedo" value="0.9, 0.5, 0.2"/></medium>
<shape type="shapegroup" id="group">
<shape type="cube"><ref id="plastic"/><transform name="to_world"></transform></shape>
<shape type="sphere"><point name="center" x="0.2" y="0" z="1.4"/><float name="radius" value="0.45"/><ref id="metal"/><transform name="to_world"></transform></shape>
<shape type="cylinder"><float name="radius" value="0.3"/><ref id="glass"/><ref name="interior" id="fog"/><transform name="to_world"><translate x="1.4" y="-0.5"/></transform></shape>
</shape>
<shape type="instance"><ref id="group"/><transform name="to_world"><rotate z="1" angle="30"/><scale value="0.7"/><translate x="-1.2" y="0.3"/></transform></shape>
<shape type="instance"><ref id="group"/><transform name="to_world"><scale x="0.5" y="1.3" z="0.8"/><translate x="1.1" y="-0.2" z="0.1"/></transform></shape>
<shape type="instance"><ref id="group"/><transform name="to_world"><rotate x="0.3" y="1" z="0.2" angle="-50"/><translate y="1.2" z="0.4"/></transform></shape>
<shape type="instance"><ref id="group"/><transform name="to_world"><scale x="-0.6" y="0.6" z="0.6"/><translate x="0.2" y="-1.6" z="0.2"/></transform></shape>
</scene>
