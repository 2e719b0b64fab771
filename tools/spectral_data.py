"""CIE data shared by tools/make-spectral-tables and tools/make-rgb-to-spectrum, sampled from Mitsuba 3's
Python API (scalar_spectral variant, no LLVM needed) and derived from the CIE's and ITU's definitions.
See tools/make-spectral-tables for what each quantity is and why it is computed this way."""
import numpy as np
import mitsuba as mi

mi.set_variant("scalar_spectral")
mi.set_log_level(mi.LogLevel.Error)

MITSUBA_VERSION = mi.__version__
LAMBDA_MIN, LAMBDA_MAX = 360, 830
WAVELENGTHS = np.arange(LAMBDA_MIN, LAMBDA_MAX + 1, dtype=np.float64)


def trapezoid_weights(n):
    """Weights of the trapezoidal rule on n samples 1 nm apart."""
    w = np.ones(n)
    w[0] = w[-1] = 0.5
    return w


def cie_xyz():
    """x̄, ȳ, z̄ at WAVELENGTHS, shape (471, 3)."""
    return np.array([[float(c) for c in mi.cie1931_xyz(float(w))] for w in WAVELENGTHS])


def d65():
    """D65 at WAVELENGTHS, 100 at 560 nm."""
    values = np.array([float(mi.cie_d65(float(w))) for w in WAVELENGTHS])
    return values * (100.0 / values[560 - LAMBDA_MIN])


def illuminant_a():
    """CIE illuminant A at WAVELENGTHS from its CIE 15:2004 definition, 100 at 560 nm."""
    c2 = 1.435e7
    w = WAVELENGTHS
    return 100.0 * (560.0 / w) ** 5 * (np.exp(c2 / (2848.0 * 560.0)) - 1.0) / (np.exp(c2 / (2848.0 * w)) - 1.0)


def xyz_to_rec709(xyz, illuminant):
    """XYZ → linear Rec.709 from the BT.709 primaries and the white of `illuminant` under `xyz`."""

    def xy_to_xyz(x, y):
        return np.array([x / y, 1.0, (1.0 - x - y) / y])

    weights = trapezoid_weights(len(WAVELENGTHS))
    white = (weights * illuminant) @ xyz
    white = white / white[1]
    primaries = np.stack([xy_to_xyz(0.64, 0.33), xy_to_xyz(0.30, 0.60), xy_to_xyz(0.15, 0.06)], axis=1)
    scale = np.linalg.solve(primaries, white)
    return np.linalg.inv(primaries * scale)
