<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="4"/></integrator>
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 3, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="64"/><rfilter type="box"/></film></sensor>
  <bsdf type="diffuse" id="red"><rgb name="reflectance" value="0.8, 0.2, 0.2"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
    <bsdf type="twosided"><bsdf type="blendbsdf"><float name="weight" value="0.3"/><ref id="red"/>
      <bsdf type="roughconductor"><string name="material" value="Au"/></bsdf></bsdf></bsdf></shape>
  <shape type="sphere"><float name="radius" value="0.5"/>
    <bsdf type="blendbsdf"><texture type="checkerboard" name="weight"><float name="uvscale" value="4"/></texture>
      <bsdf type="blendbsdf"><ref id="red"/><bsdf type="dielectric"/></bsdf><bsdf type="plastic"/></bsdf></shape>
  <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>
</scene>
