<?xml version="1.0"?>
<scene version="0.3.0">
  <camera type="perspective"><float name="fov" value="40"/><boolean name="mapSmallerSide" value="false"/>
    <transform name="toWorld"><lookAt origin="0, 0, -5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
    <film type="exrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></camera>
  <shape type="rectangle"><bsdf type="diffuse"/><luminaire type="area"><rgb name="intensity" value="4"/></luminaire></shape>
  <luminaire type="directional"><vector name="direction" x="0" y="-1" z="0"/><rgb name="intensity" value="2"/></luminaire>
</scene>
