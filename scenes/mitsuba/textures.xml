<?xml version="1.0" encoding="utf-8"?>
<!-- Textures: a checkerboard floor (to_uv scaled so the rectangle shows 8x8 cells), a bitmap (PNG, sRGB)
     on an upright rectangle facing the camera, and the same bitmap on a sphere (its u runs around +y,
     v from the top pole), lit by a point light and a constant sky. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 2.5, 6" target="0, 0.8, 0" up="0, 1, 0"/>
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

    <texture type="bitmap" id="grid">
        <string name="filename" value="textures/grid.png"/>
        <string name="filter_type" value="nearest"/>
    </texture>

    <emitter type="point">
        <point name="position" x="2" y="5" z="4"/>
        <rgb name="intensity" value="30"/>
    </emitter>
    <emitter type="constant">
        <rgb name="radiance" value="0.3"/>
    </emitter>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="4"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.8, 0.8, 0.75"/>
                <rgb name="color1" value="0.1, 0.1, 0.15"/>
                <transform name="to_uv">
                    <scale x="4" y="4"/>
                </transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.2" y="1.2" z="1"/>
            <translate x="-1.3" y="1.3" z="-0.5"/>
        </transform>
        <bsdf type="diffuse">
            <ref name="reflectance" id="grid"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.4" y="0.8" z="0.3"/>
        <float name="radius" value="0.8"/>
        <bsdf type="diffuse">
            <ref name="reflectance" id="grid"/>
        </bsdf>
    </shape>
</scene>
