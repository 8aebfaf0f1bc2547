<?xml version="1.0" encoding="utf-8"?>
<!-- Two rooms joined by a door left ajar: the camera's room is dark but for what comes through
     a 6 cm gap from the brightly lit room next door, where the only light hangs under the
     ceiling. Light reaches the visible walls after at least two bounces through the gap: plain
     path tracing finds the gap by chance, guiding learns where it is. Mitsuba 3 dialect (0.6
     reads it with toWorld / sampleCount); box filter. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="12"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="70"/>
        <transform name="to_world">
            <lookat origin="-1.85, -0.2, -0.85" target="0, -0.35, 0.3" up="0, 1, 0"/>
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

    <bsdf type="twosided" id="plaster">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.75, 0.73, 0.70"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="wood">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.45, 0.30, 0.18"/>
        </bsdf>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <!-- Both rooms: the box [-2, 2] x [-1, 1] x [-1, 1], seen from inside (two-sided walls). -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="2" y="1" z="1"/>
        </transform>
        <ref id="plaster"/>
    </shape>

    <!-- The dividing wall at x = 0, 5 cm thick, with the doorway z in [0.2, 0.8] below
         y = 0.6; the door hangs in it almost closed, leaving a gap at z in [0.74, 0.8]. -->
    <shape type="cube">  <!-- wall, z in [-1, 0.2] -->
        <transform name="to_world">
            <scale x="0.025" y="1" z="0.6"/>
            <translate x="0" y="0" z="-0.4"/>
        </transform>
        <ref id="plaster"/>
    </shape>
    <shape type="cube">  <!-- wall, z in [0.8, 1] -->
        <transform name="to_world">
            <scale x="0.025" y="1" z="0.1"/>
            <translate x="0" y="0" z="0.9"/>
        </transform>
        <ref id="plaster"/>
    </shape>
    <shape type="cube">  <!-- lintel above the doorway, y in [0.6, 1] -->
        <transform name="to_world">
            <scale x="0.025" y="0.2" z="0.3"/>
            <translate x="0" y="0.8" z="0.5"/>
        </transform>
        <ref id="plaster"/>
    </shape>
    <shape type="cube">  <!-- the door, z in [0.2, 0.74], turned 4 degrees about its hinge -->
        <transform name="to_world">
            <scale x="0.02" y="0.8" z="0.27"/>
            <translate x="0" y="-0.2" z="0.27"/>
            <rotate y="1" angle="4"/>
            <translate x="0" y="0" z="0.2"/>
        </transform>
        <ref id="wood"/>
    </shape>

    <!-- The light of the next room: a 0.5 x 0.5 square under its ceiling, facing down. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.25" y="0.25" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.1" y="0.97" z="0"/>
        </transform>
        <ref id="black"/>
        <emitter type="area">
            <rgb name="radiance" value="30, 28, 24"/>
        </emitter>
    </shape>
</scene>
