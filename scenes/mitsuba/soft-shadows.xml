<?xml version="1.0" encoding="utf-8"?>
<!-- Soft shadows from large area lights: a wide rectangle light, a disk light and an emitting sphere
     (area emitters on three shape types) over a diffuse floor, shading a cube, the icosphere OBJ and the
     wedge PLY (flip_normals is exercised on a double rectangle below the floor, unseen). Direct lighting
     only (max_depth 2) so the penumbrae dominate. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="2"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world">
            <lookat origin="0, 4, 6" target="0, 0.4, 0" up="0, 1, 0"/>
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

    <bsdf type="diffuse" id="grey">
        <rgb name="reflectance" value="0.6"/>
    </bsdf>

    <shape type="rectangle">
        <transform name="to_world">
            <scale x="1.5" y="0.6" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="-1" y="3" z="0"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="5, 4.5, 4"/>
        </emitter>
    </shape>
    <shape type="disk">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate x="1" angle="120"/>
            <translate x="2.5" y="2.2" z="1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="2, 4, 8"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="-2.6" y="1.6" z="-1"/>
        <float name="radius" value="0.3"/>
        <emitter type="area">
            <rgb name="radiance" value="12, 6, 2"/>
        </emitter>
    </shape>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="rectangle">
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
            <translate y="-0.5"/>
        </transform>
        <!-- a BSDF of its own: Mitsuba merges meshes with equal BSDFs, and refuses to merge a flipped one -->
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.45"/>
            <rotate y="1" angle="30"/>
            <translate x="-1" y="0.45" z="0.3"/>
        </transform>
        <ref id="grey"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="../meshes/icosphere.obj"/>
        <transform name="to_world">
            <scale value="0.5"/>
            <translate x="0.6" y="0.5" z="0.8"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.3, 0.2"/>
        </bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="meshes/wedge.ply"/>
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate y="1" angle="-40"/>
            <translate x="1.8" y="0" z="-0.6"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.6, 0.3"/>
        </bsdf>
    </shape>
</scene>
