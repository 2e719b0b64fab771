<?xml version="1.0" encoding="utf-8"?>
<!-- Rough dielectrics: frosted glass spheres (GGX alpha 0.05, 0.2; Beckmann 0.3) and a rough slab (cube) in front of a coloured diffuse backdrop lit by a large area light. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="10"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 2.0, 6.5" target="0, 0.8, 0" up="0, 1, 0"/>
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
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="8"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.5, 0.5"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="4" y="2" z="1"/>
            <translate y="2" z="-2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.35, 0.7"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.6" y="2" z="1"/>
            <translate x="-0.5" y="2" z="-1.99"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.7, 0.1"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.5" y="1.5" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="4" z="2.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="8, 8, 8"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.8" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.05"/>
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.8" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.3"/>
            <string name="int_ior" value="water"/>
            <string name="ext_ior" value="air"/>
            <rgb name="specular_transmittance" value="0.9, 1.0, 0.9"/>
        </bsdf>
    </shape>
</scene>
