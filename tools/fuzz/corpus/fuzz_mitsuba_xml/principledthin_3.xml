<scene version="3.0.0">
  <emitter type="constant"><rgb name="radiance" value="0.8"/></emitter>
  <shape type="sphere">
    <bsdf type="principledthin">
      <rgb name="base_color" value="0.7, 0.1, 0.1"/>
      <float name="roughness" value="0.15"/>
      <float name="spec_tint" value="0.1"/>
      <float name="anisotropic" value="0.5"/>
      <float name="spec_trans" value="0.8"/>
      <float name="diff_trans" value="0.3"/>
      <texture type="checkerboard" name="eta"><rgb name="color0" value="1.33"/><rgb name="color1" value="1.5"/></texture>
    </bsdf>
  </shape>
</scene>
