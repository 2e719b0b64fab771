<?xml version="1.0" encoding="utf-8"?>
<!-- Blackbody emitters: a 2700 K area light (left) and a 6500 K area light (right) light a white diffuse room with two white spheres; a 4000 K blackbody point light high above casts sharp shadows and a tabulated (wavelength:value) constant sky fills them. Blackbodies are in absolute units (Planck's law, W m^-2 sr^-1 nm^-1, luminance about 160 at 2700 K and 4.2e4 at 6500 K), balanced by the rectangles' sizes (1 m^2 and 0.0064 m^2) and the point light's distance. Its reference is rendered with Mitsuba's scalar_spectral variant, and prism renders it in spectral mode (the plan finds spectral data: the blackbodies and the tabulated sky). -->
<!-- make-references: variant=scalar_spectral -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 6.5" target="0, 0.8, 0" up="0, 1, 0"/>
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
    <!-- floor and back wall, white -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="6" y="3" z="1"/>
            <translate x="0" y="3" z="-2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.1" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.1" y="0.7" z="0"/>
        <float name="radius" value="0.7"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.8, 0.8"/>
        </bsdf>
    </shape>
    <!-- 2700 K, left, facing down -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.5" y="0.5" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1.8" y="3" z="1"/>
        </transform>
        <emitter type="area">
            <spectrum type="blackbody" name="radiance">
                <float name="temperature" value="2700"/>
            </spectrum>
        </emitter>
    </shape>
    <!-- 6500 K, right, facing down -->
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.04" y="0.04" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="1.8" y="3" z="1"/>
        </transform>
        <emitter type="area">
            <spectrum type="blackbody" name="radiance">
                <float name="temperature" value="6500"/>
            </spectrum>
        </emitter>
    </shape>
    <emitter type="point">
        <point name="position" x="-6" y="18" z="10"/>
        <spectrum type="blackbody" name="intensity">
            <float name="temperature" value="4000"/>
        </spectrum>
    </emitter>
    <emitter type="constant">
        <spectrum name="radiance" value="400:0.3, 500:0.6, 600:0.45, 700:0.25"/>
    </emitter>
</scene>
