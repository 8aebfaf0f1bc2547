<scene version="0.6.0">
  <integrator type="path"><integer name="maxDepth" value="5"/></integrator>
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="toWorld"><lookAt origin="0, 3, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="64"/><rfilter type="box"/></film></sensor>
  <shape type="rectangle"><transform name="toWorld"><rotate x="1" angle="-90"/><scale value="3"/></transform>
    <bsdf type="coating"><float name="intIOR" value="1.7"/><float name="thickness" value="2"/>
      <rgb name="sigmaA" value="0.1, 0.2, 0.4"/>
      <bsdf type="roughconductor"><string name="material" value="Cu"/><float name="alpha" value="0.2"/></bsdf></bsdf></shape>
  <shape type="sphere"><float name="radius" value="0.5"/>
    <bsdf type="roughcoating"><float name="alpha" value="0.05"/><string name="distribution" value="ggx"/>
      <texture type="checkerboard" name="sigmaA"><float name="uvscale" value="4"/></texture>
      <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.1"/></bsdf></bsdf></shape>
  <emitter type="point"><point name="position" x="0" y="3" z="0"/><spectrum name="intensity" value="10"/></emitter>
  <emitter type="constant"><spectrum name="radiance" value="0.2"/></emitter>
</scene>
