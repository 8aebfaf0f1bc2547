<scene version="3.0.0">
  <shape type="rectangle">
    <bsdf type="diffuse">
      <texture type="mesh_attribute" name="reflectance">
        <string name="name" value="vertex_color"/>
        <float name="scale" value="0.5"/>
      </texture>
    </bsdf>
  </shape>
</scene>
