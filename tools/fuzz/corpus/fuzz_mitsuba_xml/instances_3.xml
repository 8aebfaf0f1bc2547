<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="45"/>
    <transform name="to_world"><lookat origin="0, -5, 3" target="0, 0, 0.5" up="0, 0, 1"/></transform>
    <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/></film></sensor>
  <bsdf type="plastic" id="red"><rgb name="diffuse_reflectance" value="0.7, 0.2, 0.2"/></bsdf>
  <shape type="shapegroup" id="tree">
    <shape type="cylinder"><float name="radius" value="0.1"/><ref id="red"/></shape>
    <shape type="sphere"><point name="center" x="0" y="0" z="1.2"/><float name="radius" value="0.4"/>
      <bsdf type="roughconductor"/></shape>
    <shape type="rectangle"><boolean name="flip_normals" value="true"/>
      <transform name="to_world"><translate z="0.01"/></transform></shape>
  </shape>
  <shape type="instance"><ref id="tree"/></shape>
  <shape type="instance"><ref name="group" id="tree"/>
    <transform name="to_world"><rotate z="1" angle="40"/><scale value="0.6"/><translate x="1.5"/></transform></shape>
  <shape type="instance"><ref id="tree"/>
    <transform name="to_world"><scale x="-1" y="1.2" z="0.9"/><translate x="-1.5" y="0.5"/></transform></shape>
  <shape type="shapegroup" id="unused"><shape type="disk"/></shape>
  <emitter type="constant"><rgb name="radiance" value="0.5"/></emitter>
</scene>
