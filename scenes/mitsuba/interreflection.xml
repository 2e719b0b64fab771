<?xml version="1.0" encoding="utf-8"?>
<!-- Diffuse interreflection: an open corner of a bright orange wall, a bright blue wall and a white floor,
     lit by one point light. Most of the light on the walls near the corner arrives after one or more
     diffuse bounces (colour bleeding), which the ray tree does not compute. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="10"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="55"/>
        <transform name="to_world">
            <lookat origin="2.6, 1.8, 2.6" target="0, 0.8, 0" up="0, 1, 0"/>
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
        <point name="position" x="1.5" y="2.5" z="1.2"/>
        <rgb name="intensity" value="12, 12, 12"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="2"/>
            <rotate x="1" angle="-90"/>
            <translate x="1" z="1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.85"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="1.5" z="1"/>
            <translate x="1" y="1.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.9, 0.45, 0.1"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="1.5" z="1"/>
            <rotate y="1" angle="90"/>
            <translate y="1.5" z="1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.1, 0.4, 0.9"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="25"/>
            <translate x="0.9" y="0.3" z="0.8"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8"/>
        </bsdf>
    </shape>
</scene>
