<?xml version="1.0" encoding="utf-8"?>
<!-- Rough conductors: GGX (back row) and Beckmann (front row) at alpha 0.05, 0.15, 0.35, as gold, copper and aluminium presets, under a large area light and a dim constant sky. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="38"/>
        <transform name="to_world">
            <lookat origin="0, 3.6, 7.5" target="0, 0.5, 0" up="0, 1, 0"/>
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
            <rgb name="reflectance" value="0.4, 0.4, 0.4"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="2" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="4.5" z="1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 6, 6"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.15, 0.18, 0.25"/>
    </emitter>
    <shape type="sphere">
        <point name="center" x="-2.2" y="0.6" z="-1"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.05"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.6" z="-1"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.15"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.2" y="0.6" z="-1"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.35"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-2.2" y="0.6" z="1"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.05"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.6" z="1"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="beckmann"/>
            <float name="alpha" value="0.15"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.2" y="0.6" z="1"/>
        <float name="radius" value="0.6"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="beckmann"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.4"/>
            <rgb name="eta" value="0.2, 0.9, 1.1"/>
            <rgb name="k" value="3.9, 2.4, 2.2"/>
        </bsdf>
    </shape>
</scene>
