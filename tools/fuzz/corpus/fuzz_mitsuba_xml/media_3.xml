<?xml version="1.0" encoding="utf-8"?>
<!-- Participating media: a closed room filled with thin fog (the camera's medium), lit by a
     small ceiling light that casts light shafts past a tall block, with a glass sphere full
     of a dense, bright, forward-scattering medium (milk-like) standing in the fog. The walls
     are surfaces inside the fog (they do not change the medium); the sphere's dielectric
     boundary has the milk inside and the fog outside, so refracted paths change medium.
     Mitsuba 3 dialect (volpath, homogeneous media with albedo / sigma_t, hg phase function);
     rendered on the CPU path (the Vulkan path refuses media). Box filter. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="res" value="256"/>
    <default name="max_depth" value="16"/>

    <integrator type="volpath">
        <integer name="max_depth" value="$max_depth"/>
    </integrator>

    <medium type="homogeneous" id="fog">
        <rgb name="albedo" value="0.9, 0.9, 0.9"/>
        <float name="sigma_t" value="0.25"/>
        <phase type="hg">
            <float name="g" value="0.5"/>
        </phase>
    </medium>
    <medium type="homogeneous" id="milk">
        <rgb name="albedo" value="0.995, 0.99, 0.97"/>
        <rgb name="sigma_t" value="3, 3.5, 4"/>
        <phase type="hg">
            <float name="g" value="0.7"/>
        </phase>
    </medium>

    <sensor type="perspective">
        <float name="fov" value="65"/>
        <transform name="to_world">
            <lookat origin="0, -0.1, 0.97" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <ref id="fog"/>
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

    <!-- The room: [-1, 1]^3 (rectangles: the unit square in z = 0, normal +z, turned to face
         inwards). -->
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

    <!-- A tall block that casts a shadow through the fog. -->
    <shape type="cube">
        <transform name="to_world">
            <scale x="0.25" y="0.6" z="0.25"/>
            <rotate y="1" angle="15"/>
            <translate x="-0.4" y="-0.4" z="-0.4"/>
        </transform>
        <ref id="white"/>
    </shape>

    <!-- The glass sphere of milk, standing in the fog. -->
    <shape type="sphere">
        <point name="center" x="0.35" y="-0.65" z="0.1"/>
        <float name="radius" value="0.35"/>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
        <ref name="interior" id="milk"/>
        <ref name="exterior" id="fog"/>
    </shape>

    <!-- The light: a 0.3 x 0.3 square just below the ceiling, emitting downwards. -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.15" y="0.15" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0.1" y="0.99" z="-0.1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="30, 30, 30"/>
        </emitter>
    </shape>
</scene>
