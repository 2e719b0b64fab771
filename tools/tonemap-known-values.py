#!/usr/bin/env python3
"""Known values of the ACES (Hill) and AgX (three.js) tonemapping operators, computed here from the
published constants, independently of prism's Rust code, for src/tonemap/operators.rs's tests.

ACES: Stephen Hill's fit (BakingLab, ACES.hlsl): out = ACESOutputMat . RRTAndODTFit(ACESInputMat . in),
HLSL `mul(M, v)` with the matrices' rows as written there.
AgX: three.js's AgXToneMapping (tonemapping_pars_fragment.glsl.js): GLSL `mat3(a, b, c)` takes columns;
every matrix is applied as `M * v`, both colour-space matrices as the literal columns three.js writes;
AgxOutsetMatrix = inverse(AgxOutsetMatrixInv). The results are
before the final clamp to [0, 1].

Usage: python3 tools/tonemap-known-values.py   (needs numpy)
"""
import numpy as np

def aces(rgb):
    m_in = np.array([[0.59719, 0.35458, 0.04823],
                     [0.07600, 0.90834, 0.01566],
                     [0.02840, 0.13383, 0.83777]])
    m_out = np.array([[1.60475, -0.53108, -0.07367],
                      [-0.10208, 1.10813, -0.00605],
                      [-0.00327, -0.07276, 1.07602]])
    v = m_in @ np.asarray(rgb, dtype=np.float64)
    a = v * (v + 0.0245786) - 0.000090537
    b = v * (0.983729 * v + 0.4329510) + 0.238081
    return m_out @ (a / b)

def glsl_mat3(*columns):
    return np.array(columns, dtype=np.float64).T

def agx(rgb):
    rec2020_to_srgb = glsl_mat3([1.6605, -0.1246, -0.0182], [-0.5876, 1.1329, -0.1006], [-0.0728, -0.0083, 1.1187])
    srgb_to_rec2020 = glsl_mat3([0.6274, 0.0691, 0.0164], [0.3293, 0.9195, 0.0880], [0.0433, 0.0113, 0.8956])
    inset = glsl_mat3([0.856627153315983, 0.137318972929847, 0.11189821299995],
                      [0.0951212405381588, 0.761241990602591, 0.0767994186031903],
                      [0.0482516061458583, 0.101439036467562, 0.811302368396859])
    outset_inv = glsl_mat3([0.899796955911611, 0.11142098895748, 0.11142098895748],
                           [0.0871996192028351, 0.875575586156966, 0.0871996192028349],
                           [0.013003424885555, 0.0130034248855548, 0.801379391839686])
    outset = np.linalg.inv(outset_inv)
    min_ev, max_ev = -12.47393, 4.026069
    c = srgb_to_rec2020 @ np.asarray(rgb, dtype=np.float64)
    c = inset @ c
    c = np.maximum(c, 1e-10)
    c = np.clip((np.log2(c) - min_ev) / (max_ev - min_ev), 0.0, 1.0)
    x2 = c * c; x4 = x2 * x2
    c = 15.5 * x4 * x2 - 40.14 * x4 * c + 31.96 * x4 - 6.868 * x2 * c + 0.4298 * x2 + 0.1191 * c - 0.00232
    c = outset @ c
    c = np.power(np.maximum(c, 0.0), 2.2)
    return rec2020_to_srgb @ c

for name, f in [("aces", aces), ("agx", agx)]:
    for rgb in [(0.18, 0.18, 0.18), (1.0, 1.0, 1.0), (1.0, 0.1, 0.01), (0.05, 0.4, 2.0)]:
        print(name, rgb, ", ".join("%.9f" % v for v in f(rgb)))
