<?xml version="1.0"?>
<scene version="0.6.0">
  <default name="spp" value="4"/>
  <integrator type="path"><integer name="maxDepth" value="3"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="45"/><string name="fovAxis" value="x"/>
    <transform name="toWorld"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="$spp"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="box"/></film>
  </sensor>
  <bsdf type="roughplastic" id="p"><float name="alpha" value="0.2"/>
    <srgb name="diffuseReflectance" value="#808040"/></bsdf>
  <shape type="rectangle"><transform name="toWorld"><scale value="2"/><rotate x="1" angle="30"/>
    <translate z="-1"/></transform><ref id="p"/></shape>
  <shape type="sphere"><point name="center" x="0" y="1" z="0"/><float name="radius" value="0.3"/>
    <emitter type="area"><spectrum name="radiance" value="400:1, 500:2, 600:3, 700:4"/></emitter></shape>
  <shape type="cube"><bsdf type="twosided"><bsdf type="conductor"><string name="material" value="Cu"/></bsdf></bsdf></shape>
  <shape type="disk"><boolean name="flipNormals" value="true"/><bsdf type="dielectric"/></shape>
  <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
  <emitter type="point"><point name="position" x="1" y="2" z="3"/><rgb name="intensity" value="5"/></emitter>
  <emitter type="spot"><float name="cutoffAngle" value="30"/><rgb name="intensity" value="5"/></emitter>
  <emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/><rgb name="irradiance" value="1"/></emitter>
</scene>
