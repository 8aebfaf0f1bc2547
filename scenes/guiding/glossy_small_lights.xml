<?xml version="1.0" encoding="utf-8"?>
<!-- Rough metal and rough glass lit by two small, bright lights: glossy-to-light and
     glossy-diffuse-glossy paths (caustics on the floor behind the glass) that BSDF sampling
     rarely finds and NEE cannot reach through the glass. GGX explicitly (Mitsuba's rough
     BSDFs default to Beckmann). Mitsuba 3 dialect (0.6 reads it with toWorld / sampleCount);
     box filter. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="10"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4.2" target="0, 0.45, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="diffuse" id="floor">
        <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
    </bsdf>
    <bsdf type="roughconductor" id="metal">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.12"/>
        <string name="material" value="Au"/>
    </bsdf>
    <bsdf type="roughdielectric" id="glass">
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.06"/>
        <float name="int_ior" value="1.5"/>
        <float name="ext_ior" value="1.0"/>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <!-- Floor (y = 0) and back wall (z = -2). -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="4" y="4" z="1"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="floor"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="4" y="2" z="1"/>
            <translate x="0" y="2" z="-2"/>
        </transform>
        <ref id="floor"/>
    </shape>

    <shape type="sphere">
        <point name="center" x="-0.65" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <ref id="metal"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.65" y="0.5" z="0.3"/>
        <float name="radius" value="0.5"/>
        <ref id="glass"/>
    </shape>

    <!-- Two 10 cm lights facing down, one behind the glass sphere. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.05" y="0.05" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-0.4" y="2.2" z="0.6"/>
        </transform>
        <ref id="black"/>
        <emitter type="area">
            <rgb name="radiance" value="600, 560, 500"/>
        </emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.05" y="0.05" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.2" y="1.6" z="-0.8"/>
        </transform>
        <ref id="black"/>
        <emitter type="area">
            <rgb name="radiance" value="600, 560, 500"/>
        </emitter>
    </shape>
</scene>
