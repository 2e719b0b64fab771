<?xml version="1.0" encoding="utf-8"?>
<!-- Tabulated (wavelength:value) reflectances: a diffuse sphere with a step reflectance (0 below 550 nm, 0.9 above: orange, outside the Rec.709 gamut), a diffuse sphere with a narrow green band, a plastic sphere with a tabulated blue diffuse_reflectance, on a floor with a tabulated beige reflectance, under a white area light and a dim constant sky; max_depth 4, so light that bounces between the floor and the spheres multiplies the spectra per wavelength (not their RGB colours). Its reference is rendered with Mitsuba's scalar_spectral variant, and prism renders it in spectral mode (the plan finds spectral data: the tabulated reflectances). -->
<!-- make-references: variant=scalar_spectral -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <integrator type="path">
        <integer name="max_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0, 2.6, 6.5" target="0, 0.55, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="160"/>
            <integer name="height" value="96"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="8"/>
            <rotate x="1" angle="-90"/>
        </transform>
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="400:0.3, 500:0.5, 600:0.7, 700:0.75"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale x="2" y="1.5" z="1"/>
            <rotate x="1" angle="90"/>
            <translate x="0" y="4" z="1"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="5, 5, 5"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.15, 0.15, 0.15"/>
    </emitter>
    <shape type="sphere">
        <point name="center" x="-1.6" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="360:0, 549:0, 551:0.9, 830:0.9"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="0" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="diffuse">
            <spectrum name="reflectance" value="400:0.05, 500:0.05, 530:0.85, 560:0.85, 590:0.05, 700:0.05"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1.6" y="0.6" z="0"/>
        <float name="radius" value="0.6"/>
        <bsdf type="plastic">
            <spectrum name="diffuse_reflectance" value="400:0.8, 470:0.7, 520:0.1, 700:0.05"/>
        </bsdf>
    </shape>
</scene>
