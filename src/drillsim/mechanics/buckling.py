"""Critical buckling loads of pipe in a hole (seed 3.2).

Inclined hole, Dawson & Paslay (1984) for the onset of sinusoidal (lateral) buckling::

    F_sin = 2 sqrt(E I w sin(inc) / r)

and, exactly as the seed writes it, the onset of helical buckling of Chen, Lin & Cheatham
(SPE 19176, 1990)::

    F_hel = 2 sqrt(2) sqrt(E I w sin(inc) / r)

The coefficient ``2 sqrt(2)`` *replaces* Dawson-Paslay's 2 -- it does not multiply the
sinusoidal load -- so the helical onset is ``sqrt(2) = 1.414`` times the sinusoidal one.

Other helical criteria for an inclined or horizontal hole, as coefficients ``c`` of
``c sqrt(E I w sin(inc) / r)`` and their ratio to Dawson-Paslay:

=================================  ============================  ==========
criterion                          c                             F_hel/F_sin
=================================  ============================  ==========
Chen, Lin & Cheatham (1990), used  2 sqrt(2) = 2.828             1.414
Wu & Juvkam-Wold (1993), loading   2 (2 sqrt(2) - 1) = 3.657     1.828
=================================  ============================  ==========

Wu & Juvkam-Wold (SPE 25503) argue that Chen's load is the average load of the helical
build-up and that a fully developed helix needs about 1.8 times the sinusoidal load; it is
the most lenient of the published forms. The seed's (Chen's) value, the conservative one, is
used: drilling ahead with the string helically buckled is what the limit must prevent.

Near-vertical hole: ``sin(inc) -> 0`` would give a zero critical load, i.e. a vertical string
would buckle under any compression, which it does not: the pipe's own weight stabilises it.
Below the inclination at which Dawson-Paslay falls under it, the vertical-hole criterion of
Wu & Juvkam-Wold (1993) for a string loaded at its lower end is used instead::

    F_sin,v = 2.55 (E I w^2)^(1/3),   F_hel,v = 5.55 (E I w^2)^(1/3)

(Lubinski's 1950 value for the sinusoidal onset is 1.94; 2.55 includes the lateral
constraint of the wall). The criterion used is the larger of the two, so it is continuous in
inclination and never zero.
"""

from __future__ import annotations

import numpy as np

from drillsim._validate import as_array

__all__ = [
    "HELICAL_COEFFICIENT",
    "SINUSOIDAL_COEFFICIENT",
    "helical_buckling_load",
    "sinusoidal_buckling_load",
    "vertical_buckling_loads",
]

#: Seed 3.2 / Dawson & Paslay (1984): coefficient of sqrt(E I w sin(inc) / r), sinusoidal onset.
SINUSOIDAL_COEFFICIENT = 2.0
#: Seed 3.2 / Chen, Lin & Cheatham (1990): coefficient of sqrt(E I w sin(inc) / r), helical
#: onset. It takes the place of Dawson-Paslay's 2; the helical load is sqrt(2) times the
#: sinusoidal one.
HELICAL_COEFFICIENT = 2.0 * np.sqrt(2.0)
#: Wu & Juvkam-Wold (1993) vertical-hole coefficients, sinusoidal and helical.
_VERTICAL_SIN = 2.55
_VERTICAL_HEL = 5.55


def _beam_args(youngs_modulus, moment_of_inertia, buoyed_weight):
    """The pipe's E [Pa], I [m^4] and buoyed weight [N/m], checked > 0."""
    e = as_array("youngs_modulus", youngs_modulus, lo=0.0, lo_open=True, unit="Pa", ndim=None)
    i = as_array(
        "moment_of_inertia", moment_of_inertia, lo=0.0, lo_open=True, unit="m^4", ndim=None
    )
    w = as_array("buoyed_weight", buoyed_weight, lo=0.0, lo_open=True, unit="N/m", ndim=None)
    return e, i, w


def _args(youngs_modulus, moment_of_inertia, buoyed_weight, inclination, radial_clearance):
    e, i, w = _beam_args(youngs_modulus, moment_of_inertia, buoyed_weight)
    inc = as_array("inclination", inclination, lo=0.0, hi=180.0, unit="deg", ndim=None)
    r = as_array("radial_clearance", radial_clearance, lo=0.0, lo_open=True, unit="m", ndim=None)
    return np.broadcast_arrays(e, i, w, inc, r)


def vertical_buckling_loads(youngs_modulus, moment_of_inertia, buoyed_weight):
    """Vertical-hole critical loads (sinusoidal, helical) [N], Wu & Juvkam-Wold (1993).

    Parameters
    ----------
    youngs_modulus : array_like
        [Pa].
    moment_of_inertia : array_like
        Area moment of inertia [m^4].
    buoyed_weight : array_like
        [N/m].

    Each is > 0 (a zero or NaN is refused, naming it).

    Examples
    --------
    5 in drill pipe (E I = 207 GPa x 4.9e-6 m^4) of 260 N/m buoyed: ``(E I w^2)^(1/3)`` is
    4,093 N, times 2.55 and 5.55:

    >>> [round(float(x)) for x in vertical_buckling_loads(207e9, 4.9e-6, 260.0)]
    [10437, 22716]
    """
    return _vertical(*_beam_args(youngs_modulus, moment_of_inertia, buoyed_weight))


def _vertical(e, i, w):
    """:func:`vertical_buckling_loads` of checked arrays."""
    base = np.cbrt(np.asarray(e) * i * np.square(w))
    return _VERTICAL_SIN * base, _VERTICAL_HEL * base


def sinusoidal_buckling_load(
    youngs_modulus, moment_of_inertia, buoyed_weight, inclination, radial_clearance
):
    """Compression at which the pipe starts to buckle sinusoidally [N].

    Parameters
    ----------
    youngs_modulus : array_like
        [Pa].
    moment_of_inertia : array_like
        Area moment of inertia of the pipe body, I = pi/64 (OD^4 - ID^4) [m^4].
    buoyed_weight : array_like
        Buoyed weight per length [N/m], > 0.
    inclination : array_like
        Hole inclination [deg], in [0, 180].
    radial_clearance : array_like
        (hole diameter - pipe OD) / 2 [m], > 0.

    Returns
    -------
    numpy.ndarray or float
        ``max(2 sqrt(E I w sin(inc) / r), 2.55 (E I w^2)^(1/3))`` [N] -- Dawson & Paslay
        (1984), with the vertical-hole criterion where it is larger (module docstring).

    Examples
    --------
    5 in drill pipe in 8.5 in hole at 60 deg:

    >>> round(float(sinusoidal_buckling_load(207e9, 4.9e-6, 260.0, 60.0, 0.0445)))
    143280
    """
    e, i, w, inc, r = _args(
        youngs_modulus, moment_of_inertia, buoyed_weight, inclination, radial_clearance
    )
    dp = SINUSOIDAL_COEFFICIENT * np.sqrt(e * i * w * np.sin(np.radians(inc)) / r)
    vert, _ = _vertical(e, i, w)
    out = np.maximum(dp, vert)
    return float(out) if out.ndim == 0 else out


def helical_buckling_load(
    youngs_modulus, moment_of_inertia, buoyed_weight, inclination, radial_clearance
):
    """Compression at which the pipe buckles helically [N].

    Same arguments and units as :func:`sinusoidal_buckling_load`.

    Returns
    -------
    numpy.ndarray or float
        ``max(2 sqrt(2) sqrt(E I w sin(inc) / r), 5.55 (E I w^2)^(1/3))`` [N] -- seed 3.2,
        Chen, Lin & Cheatham (1990), with the vertical-hole criterion of Wu & Juvkam-Wold
        (1993) as the floor (module docstring). Inclined, this is ``sqrt(2)`` times
        :func:`sinusoidal_buckling_load`.

    Examples
    --------
    5 in drill pipe in 8.5 in hole at 60 deg (the sinusoidal example times sqrt(2)):

    >>> round(float(helical_buckling_load(207e9, 4.9e-6, 260.0, 60.0, 0.0445)))
    202628
    """
    e, i, w, inc, r = _args(
        youngs_modulus, moment_of_inertia, buoyed_weight, inclination, radial_clearance
    )
    hel = HELICAL_COEFFICIENT * np.sqrt(e * i * w * np.sin(np.radians(inc)) / r)
    _, vert = _vertical(e, i, w)
    out = np.maximum(hel, vert)
    return float(out) if out.ndim == 0 else out
