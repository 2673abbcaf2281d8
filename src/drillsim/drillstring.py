"""Drill-string description: materials, components and the string they make.

Components are listed from the bit upward, the way a BHA tally reads. The string shared by
torque & drag, buckling, torsional dynamics and hydraulics is this one description; each
module samples the properties it needs along the string with :meth:`DrillString.sample`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from drillsim._validate import as_array, as_scalar
from drillsim.units import STANDARD_GRAVITY

__all__ = [
    "ALUMINIUM",
    "STEEL",
    "TITANIUM",
    "Component",
    "DrillString",
    "Material",
    "StringSample",
    "axial_stiffness",
    "buoyed_weight",
]

G = STANDARD_GRAVITY  # standard gravity [m/s^2], the units layer's


@dataclass(frozen=True)
class Material:
    """Pipe material.

    Attributes
    ----------
    density : float
        [kg/m^3].
    youngs_modulus : float
        [Pa].
    poisson_ratio : float
        [-].
    name : str
    """

    density: float
    youngs_modulus: float
    poisson_ratio: float
    name: str = ""

    def __post_init__(self):
        as_scalar("density", self.density, lo=0.0, lo_open=True, unit="kg/m^3")
        as_scalar("youngs_modulus", self.youngs_modulus, lo=0.0, lo_open=True, unit="Pa")
        # a stable isotropic solid: -1 < nu < 0.5
        as_scalar("poisson_ratio", self.poisson_ratio, lo=-1.0, hi=0.5, lo_open=True, hi_open=True)

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa] (seed 3.3)."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))


STEEL = Material(7850.0, 207e9, 0.30, "steel")
ALUMINIUM = Material(2800.0, 72e9, 0.33, "aluminium")
TITANIUM = Material(4500.0, 113e9, 0.34, "titanium")


@dataclass(frozen=True)
class Component:
    """One component of the string (drill pipe, HWDP, collar, MWD, motor, RSS, bit sub ...).

    Attributes
    ----------
    kind : str
        ``"drill_pipe"``, ``"hwdp"``, ``"collar"``, ``"bha"`` (any BHA tool), ``"bit"``.
    od, id : float
        Body outer and inner diameter [m].
    length : float
        [m].
    linear_weight : float or None
        Adjusted weight in air per length, tool joints included [N/m]; computed from the
        body and tool-joint cross-sections and the material if None.
    tool_joint_od, tool_joint_id : float or None
        Tool-joint diameters [m] (pipe only).
    tool_joint_length : float
        Length of one tool joint (box + pin) [m].
    joint_length : float
        Length of one joint of pipe [m].
    material : Material
    name : str
    """

    kind: str
    od: float
    id: float
    length: float
    linear_weight: float | None = None
    tool_joint_od: float | None = None
    tool_joint_id: float | None = None
    tool_joint_length: float = 0.0
    joint_length: float = 9.144
    material: Material = STEEL
    name: str = ""

    def __post_init__(self):
        label = self.name or self.kind
        as_scalar(f"{label}.od", self.od, lo=0.0, lo_open=True, unit="m")
        as_scalar(f"{label}.id", self.id, lo=0.0, unit="m")
        if self.id >= self.od:
            raise ValueError(f"{label}.id ({self.id} m) must be smaller than od ({self.od} m)")
        as_scalar(f"{label}.length", self.length, lo=0.0, lo_open=True, unit="m")
        if self.linear_weight is not None:
            as_scalar(
                f"{label}.linear_weight", self.linear_weight, lo=0.0, lo_open=True, unit="N/m"
            )
        if self.tool_joint_od is not None:
            as_scalar(f"{label}.tool_joint_od", self.tool_joint_od, lo=self.od, unit="m")
        if self.tool_joint_id is not None:
            as_scalar(f"{label}.tool_joint_id", self.tool_joint_id, lo=0.0, unit="m")
            if self.tool_joint_od is not None and self.tool_joint_id >= self.tool_joint_od:
                raise ValueError(
                    f"{label}.tool_joint_id ({self.tool_joint_id} m) must be smaller than "
                    f"tool_joint_od ({self.tool_joint_od} m)"
                )
        as_scalar(f"{label}.tool_joint_length", self.tool_joint_length, lo=0.0, unit="m")
        as_scalar(f"{label}.joint_length", self.joint_length, lo=0.0, lo_open=True, unit="m")
        if self.tool_joint_length >= self.joint_length:
            raise ValueError(f"{label}.tool_joint_length must be shorter than joint_length")

    # -- section properties ------------------------------------------------------------------
    @property
    def tj_fraction(self) -> float:
        """Fraction of the length that is tool joint [-]."""
        return self.tool_joint_length / self.joint_length if self.tool_joint_od else 0.0

    @property
    def steel_area(self) -> float:
        """Length-averaged cross-section of material [m^2], tool joints included."""
        body = math.pi / 4.0 * (self.od**2 - self.id**2)
        if not self.tool_joint_od:
            return body
        tj_id = self.tool_joint_id if self.tool_joint_id is not None else self.id
        tj = math.pi / 4.0 * (self.tool_joint_od**2 - tj_id**2)
        f = self.tj_fraction
        return (1 - f) * body + f * tj

    @property
    def weight_in_air(self) -> float:
        """Weight in air per length [N/m]."""
        if self.linear_weight is not None:
            return float(self.linear_weight)
        return self.material.density * G * self.steel_area

    @property
    def inner_area(self) -> float:
        """Length-averaged bore area [m^2]."""
        body = math.pi / 4.0 * self.id**2
        if not self.tool_joint_od:
            return body
        tj_id = self.tool_joint_id if self.tool_joint_id is not None else self.id
        f = self.tj_fraction
        return (1 - f) * body + f * math.pi / 4.0 * tj_id**2

    @property
    def contact_radius(self) -> float:
        """Radius at which the string touches the wall [m]: the tool joint's, else the body's."""
        return 0.5 * (self.tool_joint_od or self.od)

    @property
    def moment_of_inertia(self) -> float:
        """Area moment of inertia of the body I = pi/64 (OD^4 - ID^4) [m^4] (seed 3.2)."""
        return math.pi / 64.0 * (self.od**4 - self.id**4)

    @property
    def polar_moment(self) -> float:
        """Polar moment of the body J = pi/32 (OD^4 - ID^4) [m^4] (seed 3.3)."""
        return math.pi / 32.0 * (self.od**4 - self.id**4)


@dataclass(frozen=True)
class StringSample:
    """String properties sampled at points along the hole (one value per point).

    All arrays have the units of the :class:`Component` attributes of the same name;
    ``weight_in_air`` [N/m], ``steel_area``, ``inner_area`` [m^2], ``moment_of_inertia`` and
    ``polar_moment`` [m^4], ``youngs_modulus``, ``shear_modulus`` [Pa], ``density`` [kg/m^3],
    ``component`` the index of the component in the string.
    """

    od: np.ndarray
    id: np.ndarray
    weight_in_air: np.ndarray
    steel_area: np.ndarray
    inner_area: np.ndarray
    contact_radius: np.ndarray
    moment_of_inertia: np.ndarray
    polar_moment: np.ndarray
    youngs_modulus: np.ndarray
    shear_modulus: np.ndarray
    density: np.ndarray
    component: np.ndarray


@dataclass(frozen=True)
class DrillString:
    """A drill string, components listed from the bit upward.

    The top component is the pipe that reaches the surface: :meth:`to_depth` lengthens or
    shortens it to put the bit at a given depth, as a rig adds or removes stands.
    """

    components: tuple[Component, ...] = field(default_factory=tuple)
    name: str = ""

    def __post_init__(self):
        comps = tuple(self.components)
        if not comps:
            raise ValueError("drill string needs at least one component")
        object.__setattr__(self, "components", comps)

    @property
    def length(self) -> float:
        """Total length [m]."""
        return float(sum(c.length for c in self.components))

    @property
    def bha_length(self) -> float:
        """Length of everything below the top component [m]."""
        return float(sum(c.length for c in self.components[:-1]))

    @property
    def boundaries(self) -> np.ndarray:
        """Distance from the bit of the top of each component [m]."""
        return np.cumsum([c.length for c in self.components])

    def to_depth(self, bit_depth: float) -> DrillString:
        """The same string with its top component sized so the bit is at ``bit_depth`` [m]."""
        bit_depth = as_scalar("bit_depth", bit_depth, lo=0.0, lo_open=True, unit="m")
        below = self.bha_length
        if bit_depth <= below:
            # Shallower than the BHA: keep the components that fit, the last one cut.
            kept, total = [], 0.0
            for c in self.components:
                if total + c.length >= bit_depth:
                    kept.append(replace(c, length=bit_depth - total))
                    break
                kept.append(c)
                total += c.length
            return DrillString(tuple(kept), self.name)
        top = replace(self.components[-1], length=bit_depth - below)
        return DrillString((*self.components[:-1], top), self.name)

    def weight_in_air(self) -> float:
        """Weight of the whole string in air [N]."""
        return float(sum(c.weight_in_air * c.length for c in self.components))

    def sample(self, distance_from_bit) -> StringSample:
        """Properties at distances from the bit [m] (beyond the top: the top component's)."""
        x = as_array("distance_from_bit", distance_from_bit, lo=0.0, unit="m", ndim=None)
        idx = np.searchsorted(self.boundaries, x, side="left")
        idx = np.clip(idx, 0, len(self.components) - 1)
        comps = self.components

        def col(fn):
            return np.array([fn(c) for c in comps], dtype=float)[idx]

        return StringSample(
            od=col(lambda c: c.od),
            id=col(lambda c: c.id),
            weight_in_air=col(lambda c: c.weight_in_air),
            steel_area=col(lambda c: c.steel_area),
            inner_area=col(lambda c: c.inner_area),
            contact_radius=col(lambda c: c.contact_radius),
            moment_of_inertia=col(lambda c: c.moment_of_inertia),
            polar_moment=col(lambda c: c.polar_moment),
            youngs_modulus=col(lambda c: c.material.youngs_modulus),
            shear_modulus=col(lambda c: c.material.shear_modulus),
            density=col(lambda c: c.material.density),
            component=idx,
        )


def buoyed_weight(weight_in_air, steel_area, inner_area, mud_density_out, mud_density_in=None):
    """Buoyed (effective) weight per length of pipe with mud inside and outside [N/m].

    Archimedes on the closed pipe: the effective weight is the weight in air less the weight
    of the mud displaced by the outer area plus the weight of the mud inside::

        w_b = w_air - rho_o g (A_s + A_i) + rho_i g A_i

    With the same mud inside and outside this is the familiar ``w_air (1 - rho_m / rho_s)``
    when ``w_air = rho_s g A_s``.

    Parameters
    ----------
    weight_in_air : array_like
        [N/m].
    steel_area, inner_area : array_like
        Cross-section of material and of the bore [m^2].
    mud_density_out : float
        Mud density in the annulus [kg/m^3].
    mud_density_in : float, optional
        Mud density inside the string [kg/m^3]; the annulus mud if not given.

    Returns
    -------
    numpy.ndarray
        [N/m].

    Examples
    --------
    >>> a = 0.00392  # 5 in 19.5 ppf body, m^2
    >>> round(float(buoyed_weight(7850 * 9.80665 * a, a, 0.0094, 1200.0)), 1)
    255.6
    """
    rho_o = as_scalar("mud_density_out", mud_density_out, lo=0.0, hi=3000.0, unit="kg/m^3")
    rho_i = (
        rho_o
        if mud_density_in is None
        else as_scalar("mud_density_in", mud_density_in, lo=0.0, hi=3000.0, unit="kg/m^3")
    )
    w = as_array("weight_in_air", weight_in_air, lo=0.0, unit="N/m", ndim=None)
    a_s = as_array("steel_area", steel_area, lo=0.0, unit="m^2", ndim=None)
    a_i = as_array("inner_area", inner_area, lo=0.0, unit="m^2", ndim=None)
    return w - rho_o * G * (a_s + a_i) + rho_i * G * a_i


def axial_stiffness(string: DrillString, bit_depth: float) -> float:
    """Axial stiffness of the string between the hook and the bit [N/m].

    The components are springs in series::

        K_ax = 1 / sum_i L_i / (E_i A_i)

    with ``A_i`` the length-averaged steel area (tool joints included). It sets how fast the
    WOB builds when the block is lowered faster than the bit drills,
    ``dWOB/dt = K_ax (v_block - ROP)`` -- the physics of an autodriller's block control and of
    a drill-off test. Wall friction, which makes the transfer of a deviated string slower,
    is neglected.

    Parameters
    ----------
    string : DrillString
    bit_depth : float
        Bit depth [m], > 0: the top component is sized to reach it.

    Examples
    --------
    >>> pipe = Component("drill_pipe", 0.127, 0.1086, 1000.0)
    >>> round(axial_stiffness(DrillString((pipe,)), 1000.0) / 1e3)  # E A / L, 3.4e-3 m^2
    705
    """
    s = string.to_depth(bit_depth)
    compliance = sum(c.length / (c.material.youngs_modulus * c.steel_area) for c in s.components)
    return 1.0 / compliance
