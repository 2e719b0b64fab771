<?xml version="1.0" encoding="utf-8"?>
<!-- Every shape type under delta lights with direct lighting only (max_depth 2), so the ray tree is
     exact: a rectangle floor, a cube placed by a 4x4 matrix, a disk tilted toward the camera, spheres
     given by center/radius and by to_world, the OBJ icosphere (smooth vertex normals) and the PLY wedge
     with face_normals (flat), a rectangle with flip_normals below the floor (unseen), and a shape without
     a BSDF (Mitsuba's default diffuse 0.5). Checks Mitsuba's shape definitions, transforms and the units of
     point (W/sr) and directional (W/m²) emitters. -->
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

    <emitter type="point">
        <point name="position" x="-1" y="4" z="2"/>
        <rgb name="intensity" value="20, 18, 16"/>
    </emitter>
    <emitter type="directional">
        <vector name="direction" x="-1" y="-2" z="-0.5"/>
        <rgb name="irradiance" value="0.3, 0.35, 0.45"/>
    </emitter>

    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.6"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
            <translate y="-0.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.5"/>
        </bsdf>
    </shape>
    <shape type="cube">
        <!-- scale 0.45, rotate 30 degrees about +y, translate (-1, 0.45, 0.3), as one row-major matrix -->
        <transform name="to_world">
            <matrix value="0.389711 0 0.225 -1   0 0.45 0 0.45   -0.225 0 0.389711 0.3   0 0 0 1"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.7, 0.3"/>
        </bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world">
            <scale value="0.6"/>
            <rotate x="1" angle="-60"/>
            <translate x="-2.4" y="0.8" z="-0.5"/>
        </transform>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.6" y="0.35" z="1.7"/>
        <float name="radius" value="0.35"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.2, 0.3, 0.8"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <transform name="to_world">
            <scale value="0.3"/>
            <translate x="-0.2" y="0.3" z="1.6"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.8, 0.2, 0.6"/>
        </bsdf>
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
        <boolean name="face_normals" value="true"/>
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
