<?xml version="1.0" encoding="utf-8"?>
<!-- Plastic and rough plastic: a smooth plastic sphere, its nonlinear variant, and rough plastic spheres (GGX 0.1, Beckmann 0.3), lit by an area light and a dim constant sky. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="36"/>
        <transform name="to_world">
            <lookat origin="0, 2.6, 6.5" target="0, 0.6, 0" up="0, 1, 0"/>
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
            <rgb name="reflectance" value="0.6, 0.6, 0.6"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.5" y="1.5" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1" y="4.5" z="1.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="7, 7, 7"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.2"/>
    </emitter>
    <shape type="sphere">
        <point name="center" x="-2.4" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.7, 0.1, 0.1"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.6, 0.2"/>
            <boolean name="nonlinear" value="true"/>
            <float name="int_ior" value="1.6"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
            <rgb name="diffuse_reflectance" value="0.1, 0.2, 0.7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.4" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.3"/>
            <rgb name="diffuse_reflectance" value="0.8, 0.6, 0.1"/>
            <string name="int_ior" value="polypropylene"/>
        </bsdf>
    </shape>
</scene>
