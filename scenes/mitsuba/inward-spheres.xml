<?xml version="1.0" encoding="utf-8"?>
<!-- Spheres whose normals point inward: the camera inside a large flip_normals sphere that emits toward
     its centre and reflects diffusely (Mitsuba's one-sided diffuse faces its inside), around an ordinary
     diffuse sphere; a small flip_normals sphere and a sphere mirrored by a negative scale (which Mitsuba
     turns inward too), both seen from outside, so their one-sided diffuse BSDFs are black and they show
     only as silhouettes against the enclosure's light; and a sphere both flipped and mirrored (the two
     cancel: an ordinary lit sphere). Light from points on the enclosure toward the enclosure itself is
     sampled by area (Mitsuba's rule for a flipped sphere). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="5"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="55"/>
        <transform name="to_world">
            <lookat origin="0, 0.5, 3" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="160"/>
            <integer name="height" value="120"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <shape type="sphere">
        <float name="radius" value="6"/>
        <boolean name="flip_normals" value="true"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5, 0.35, 0.2"/>
        </bsdf>
        <emitter type="area">
            <rgb name="radiance" value="0.8, 0.7, 0.6"/>
        </emitter>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.4" y="-0.2" z="0"/>
        <float name="radius" value="0.9"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.85, 0.5, 0.3"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.5" y="0.6" z="-0.6"/>
        <float name="radius" value="0.5"/>
        <boolean name="flip_normals" value="true"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.9"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <transform name="to_world">
            <scale x="-0.4" y="0.4" z="0.4"/>
            <translate x="-1.3" y="-0.8" z="0.2"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.9"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world">
            <scale x="-0.35" y="0.35" z="0.35"/>
            <translate x="1.6" y="0.7" z="-0.4"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.3, 0.5, 0.9"/>
        </bsdf>
    </shape>
</scene>
