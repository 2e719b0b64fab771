<?xml version="1.0" encoding="utf-8"?>
<!-- A scene where Whitted's ray tree is exact: only delta lights (a point light and a directional light),
     one diffuse plane, a perfect mirror sphere (conductor, default material "none": eta 0, k 1), a smooth
     glass sphere (dielectric, bk7 in air) and a glass pane (a dielectric rectangle: one refracting
     interface through which part of the plane is seen, lit from behind it).

     max_depth 3 makes the path tracer compute exactly the ray tree of depth 2 (the primary ray and one
     reflected or refracted ray, lights sampled at every hit): it keeps camera-diffuse-light and
     camera-specular-diffuse-light paths and excludes the diffuse-specular-diffuse paths (the plane seeing
     itself in the mirror or in the glass), which the ray tree never computes and which no placement of a
     mirror visible in the plane can avoid. With delta lights no path reaches a light through a specular
     bounce. So light through the sphere's interior (two glass interfaces, then the plane) is beyond the
     depth: the sphere shows its Fresnel reflection only; refraction is seen through the pane. Both
     integrators must match this image. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 6" target="0, 0.7, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="320"/>
            <integer name="height" value="240"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <emitter type="point">
        <point name="position" x="-2" y="5" z="-2"/>
        <rgb name="intensity" value="40, 38, 34"/>
    </emitter>
    <emitter type="directional">
        <vector name="direction" x="0.6" y="-1.5" z="0.8"/>
        <rgb name="irradiance" value="0.6, 0.7, 0.9"/>
    </emitter>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.65, 0.55"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-1.3" y="1" z="-0.5"/>
        <float name="radius" value="1"/>
        <bsdf type="conductor"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.9" y="0.7" z="-1.2"/>
        <float name="radius" value="0.7"/>
        <bsdf type="dielectric">
            <string name="int_ior" value="bk7"/>
            <string name="ext_ior" value="air"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="-2.0" y="0.4" z="1.5"/>
        <float name="radius" value="0.4"/>
        <bsdf type="conductor">
            <string name="material" value="Cu"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="0.8" y="0.6" z="1"/>
            <rotate y="1" angle="15"/>
            <translate x="1.2" y="0.7" z="1.4"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.5"/>
        </bsdf>
    </shape>
</scene>
