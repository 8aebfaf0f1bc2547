<?xml version="1.0" encoding="utf-8"?>
<!-- A closed box whose only light, just below the ceiling, faces the ceiling: every path to the
     light bounces off the ceiling first, so all light arrives indirectly and next-event
     estimation from the walls almost never sees the emitter. Path guiding's textbook case.
     Mitsuba 3 dialect, features Mitsuba 0.6 reads too except the parameter names to_world /
     sample_count (0.6: toWorld / sampleCount). Box filter, so error per spp compares with
     Mitsuba and Tungsten (README: comparing images). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="10"/>

    <integrator type="path">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="65"/>
        <transform name="to_world">
            <lookat origin="0, -0.1, 0.97" target="0, 0, 0" up="0, 1, 0"/>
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

    <bsdf type="twosided" id="white">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.72, 0.72, 0.70"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="red">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.63, 0.065, 0.05"/>
        </bsdf>
    </bsdf>
    <bsdf type="twosided" id="green">
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.14, 0.45, 0.091"/>
        </bsdf>
    </bsdf>
    <bsdf type="diffuse" id="black">
        <rgb name="reflectance" value="0, 0, 0"/>
    </bsdf>

    <!-- The room: [-1, 1]^3, floor, ceiling and back and front walls white, left red, right
         green (rectangles: the unit square in z = 0, normal +z, turned to face inwards). -->
    <shape type="rectangle">  <!-- floor, y = -1 -->
        <transform name="to_world">
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">  <!-- ceiling, y = 1 -->
        <transform name="to_world">
            <rotate x="1" angle="90"/>
            <translate x="0" y="1" z="0"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">  <!-- back wall, z = -1 -->
        <transform name="to_world">
            <translate x="0" y="0" z="-1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">  <!-- front wall, z = 1, behind the camera -->
        <transform name="to_world">
            <rotate y="1" angle="180"/>
            <translate x="0" y="0" z="1"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="rectangle">  <!-- left wall, x = -1 -->
        <transform name="to_world">
            <rotate y="1" angle="90"/>
            <translate x="-1" y="0" z="0"/>
        </transform>
        <ref id="red"/>
    </shape>
    <shape type="rectangle">  <!-- right wall, x = 1 -->
        <transform name="to_world">
            <rotate y="1" angle="-90"/>
            <translate x="1" y="0" z="0"/>
        </transform>
        <ref id="green"/>
    </shape>

    <!-- Two blocks on the floor. -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.3" y="0.3" z="0.3"/>
            <rotate y="1" angle="-18"/>
            <translate x="0.35" y="-0.7" z="0.3"/>
        </transform>
        <ref id="white"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.3" y="0.6" z="0.3"/>
            <rotate y="1" angle="15"/>
            <translate x="-0.35" y="-0.4" z="-0.35"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- The light: a 0.3 x 0.3 square 0.15 below the ceiling, emitting upwards only (area
         emitters are one-sided); its underside is black. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.15" y="0.15" z="1"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="0.85" z="0"/>
        </transform>
        <ref id="black"/>
        <emitter type="area">
            <rgb name="radiance" value="40, 40, 40"/>
        </emitter>
    </shape>
</scene>
