<?xml version="1.0" encoding="utf-8"?>
<!-- Spectral conductors: gold, copper, silver and aluminium spheres (Mitsuba's measured eta/k presets), smooth in the back row and slightly rough (GGX, alpha 0.1) in the front row, on a grey floor under a warm area light and a dim constant sky. Its reference is rendered with Mitsuba's scalar_spectral variant, and prism renders it in spectral mode (the plan finds spectral data: the presets' measured spectra). -->
<!-- make-references: variant=scalar_spectral -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 3.2, 7.5" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="192"/>
            <integer name="height" value="128"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="8"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.45, 0.45, 0.45"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2.5" y="1.5" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="4.5" z="1.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 5.5, 5"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.2, 0.22, 0.28"/>
    </emitter>
    <shape type="sphere">
        <point name="center" x="-2.4" y="0.55" z="-0.8"/>
        <float name="radius" value="0.55"/>
        <bsdf type="conductor">
            <string name="material" value="Au"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.55" z="-0.8"/>
        <float name="radius" value="0.55"/>
        <bsdf type="conductor">
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.55" z="-0.8"/>
        <float name="radius" value="0.55"/>
        <bsdf type="conductor">
            <string name="material" value="Ag"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.4" y="0.55" z="-0.8"/>
        <float name="radius" value="0.55"/>
        <bsdf type="conductor">
            <string name="material" value="Al"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-2.4" y="0.55" z="0.9"/>
        <float name="radius" value="0.55"/>
        <bsdf type="roughconductor">
            <string name="material" value="Au"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.8" y="0.55" z="0.9"/>
        <float name="radius" value="0.55"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.8" y="0.55" z="0.9"/>
        <float name="radius" value="0.55"/>
        <bsdf type="roughconductor">
            <string name="material" value="Ag"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="2.4" y="0.55" z="0.9"/>
        <float name="radius" value="0.55"/>
        <bsdf type="roughconductor">
            <string name="material" value="Al"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
</scene>
