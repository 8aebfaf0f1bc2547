<?xml version="1.0"?>
<scene version="0.6.0">
  <integrator type="volpath"><integer name="maxDepth" value="8"/></integrator>
  <phase type="hg" id="forward"><float name="g" value="0.6"/></phase>
  <medium type="homogeneous" id="fog">
    <spectrum name="sigmaA" value="0.05"/>
    <rgb name="sigmaS" value="0.2, 0.25, 0.3"/>
    <float name="scale" value="2"/>
    <ref id="forward"/>
  </medium>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="toWorld"><lookAt origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <ref id="fog"/>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <shape type="sphere">
    <float name="radius" value="0.8"/>
    <medium type="homogeneous" name="interior">
      <string name="material" value="Lowfat Milk"/>
      <float name="scale" value="0.01"/>
    </medium>
    <ref name="exterior" id="fog"/>
  </shape>
  <shape type="cube">
    <transform name="toWorld"><scale value="0.3"/><translate x="1.2"/></transform>
    <medium type="homogeneous" name="interior">
      <spectrum name="sigmaT" value="3"/><spectrum name="albedo" value="0.8"/>
    </medium>
    <ref name="exterior" id="fog"/>
    <bsdf type="dielectric"><string name="intIOR" value="water"/></bsdf>
  </shape>
  <emitter type="point"><point name="position" x="0" y="2" z="2"/><spectrum name="intensity" value="10"/><ref id="fog"/></emitter>
</scene>
