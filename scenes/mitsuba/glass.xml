<?xml version="1.0" encoding="utf-8"?>
<!-- Caustic-free glass: a smooth glass sphere (bk7), a glass cube (dielectric with numeric int_ior), a
     thin-dielectric window pane and a twosided diffuse card, in front of a diffuse wall and floor. Only
     delta lights (point, directional), so no light path can pass through glass to a diffuse surface in
     either integrator: shadows of glass are black, and no caustics exist. The point light's intensity is a
     uniform spectrum, which Mitsuba's RGB variants turn into 60 x xyz_to_srgb(1, 1, 1) (a slightly purple
     grey) for emitters. The cube floats 0.01 above the floor: a face lying in the floor's plane would make
     which of two coincident surfaces a ray inside the cube meets up to each renderer's intersector. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="12"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0.5, 2.0, 6.5" target="0, 0.8, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="256"/>
            <integer name="height" value="192"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" x="3" y="6" z="5"/>
        <spectrum name="intensity" value="60"/>
    </emitter>
    <emitter type="directional">
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="-1, -2, -1" up="0, 1, 0"/>
        </transform>
        <rgb name="irradiance" value="0.5, 0.45, 0.4"/>
    </emitter>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="5"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6, 0.6, 0.55"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="5" y="3" z="1"/>
            <translate y="3" z="-2.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.5, 0.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.4" y="0.8" z="0"/>
        <float name="radius" value="0.8"/>
        <bsdf type="dielectric"/>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.55"/>
            <rotate y="1" angle="35"/>
            <translate x="0.6" y="0.56" z="-0.6"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.33"/>
            <float name="ext_ior" value="1.0"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="0.8" z="1"/>
            <rotate y="1" angle="-20"/>
            <translate x="1.9" y="0.8" z="0.8"/>
        </transform>
        <bsdf type="thindielectric"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.4" y="0.6" z="1"/>
            <rotate y="1" angle="150"/>
            <translate x="2.4" y="0.6" z="-1.2"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <rgb name="reflectance" value="0.8, 0.3, 0.1"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
