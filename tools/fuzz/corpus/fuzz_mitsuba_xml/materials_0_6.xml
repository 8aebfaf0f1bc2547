<?xml version="1.0"?>
<scene version="0.6.0">
  <bsdf type="roughconductor" id="b"><string name="distribution" value="Beckmann"/>
    <float name="alphaU" value="0.05"/><float name="alphaV" value="0.4"/></bsdf>
  <bsdf type="roughdielectric" id="g"><string name="distribution" value="ggx"/>
    <float name="alpha" value="0.3"/></bsdf>
  <bsdf type="roughplastic" id="p"><blackbody name="diffuseReflectance" temperature="3000K" scale="1e-4"/></bsdf>
  <shape type="cube"><ref id="b"/></shape>
  <shape type="sphere"><ref id="g"/></shape>
  <shape type="cylinder"><point name="p0" x="0" y="0" z="0"/><point name="p1" x="0" y="2" z="0"/>
    <float name="radius" value="0.3"/><ref id="b"/></shape>
  <shape type="rectangle"><ref id="p"/>
    <emitter type="area"><blackbody name="radiance" temperature="6500" scale="1e-5"/></emitter></shape>
</scene>
