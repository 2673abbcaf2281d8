"""The circulating system: standpipe pressure term by term, and ECD (seed 5).

``SPP = sum dP_in + sum dP_out + dP_tj,in + dP_tj,out + dP_surface + dP_drive + dP_bit``
(Leonov & Simonyants 2014), and the bottomhole pressure of circulation at any depth is the
hydrostatic head plus the annular friction above it plus the cuttings load.

- Tool joints (the seed's local losses), per joint of pipe of length ``l_p`` in a section of
  length ``l``::

      dP_tj,out = (l / l_p) ((D^2 - d^2) / (D^2 - d_tj^2) - 1)^2 rho V_out^2
      dP_tj,in  = (l / l_p) ((d / d_tj,in)^2 - 1)^2 rho V_in^2        (if d_tj,in < d)

  Borda-Carnot gives half of ``rho V^2 (A/A_tj - 1)^2`` for the expansion behind a joint; the
  seed's coefficient 1 also covers the contraction in front of it.
- Surface equipment: ``dP_0 = (a_sp + a_mh + a_sw + a_k) rho Q^2`` [a in 1/m^4].
- Bit nozzles: ``dP_bit = rho Q^2 / (2 C_d^2 TFA^2)`` with ``C_d = 0.95`` (Bourgoyne et al.
  1986, eq. 4.88), i.e. ``dP [psi] = 8.311e-5 rho [ppg] Q^2 [gpm] / (C_d^2 TFA^2 [in^2])``
  (the common ``/ 12,032`` form is this with ``C_d = 1``).
- Cuttings -- deviation from the seed: the seed writes the extra annular head as
  ``(1 - phi)(rho_c - rho) g L``, which is not zero without cuttings (``phi = 0``). A mixture of
  volume fraction ``phi`` of cuttings has density ``phi rho_c + (1 - phi) rho``, so the extra
  head over a vertical height ``h`` is ``phi (rho_c - rho) g h`` -- used here, with ``h`` the
  TVD (not the MD) of the loaded annulus.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba
import numpy as np

from drillsim._numba import CACHE
from drillsim._validate import as_array, as_scalar
from drillsim.drillstring import DrillString, G
from drillsim.hydraulics.bingham import LAMINAR, STATIC, TURBULENT
from drillsim.hydraulics.rheology import BinghamPlastic
from drillsim.trajectory.survey import Survey
from drillsim.wellbore import Wellbore

__all__ = [
    "CirculatingSystem",
    "CirculationResult",
    "CirculationTerms",
    "SurfaceEquipment",
    "bit_nozzle_pressure_drop",
    "cuttings_concentration",
    "cuttings_hydrostatic",
    "total_flow_area",
]

#: Wall roughness inside pipe and cased hole, and in open hole [m] (seed 5).
ROUGHNESS_CASED = 3e-4
ROUGHNESS_OPEN = 3e-3
#: Flow rates whose friction a circulating system keeps (then it starts again) [-]: the
#: pumps' flow search tries a handful of new rates a step, the requested rate recurs.
_FRICTION_RATES = 64


@dataclass(frozen=True)
class SurfaceEquipment:
    """Surface-line loss coefficients [1/m^4]: ``dP = (sum of a) rho Q^2`` (seed 5).

    The defaults are those of a typical top-drive rig (standpipe, rotary hose, swivel/gooseneck,
    top-drive washpipe and quill), about 0.25 MPa at 2,500 L/min of 1.2 sg mud; replace them
    with the rig's own (Leonov & Simonyants tabulate them by equipment size).
    """

    standpipe: float = 4.0e4
    hose: float = 3.5e4
    swivel: float = 2.0e4
    kelly: float = 2.5e4

    @property
    def coefficient(self) -> float:
        """Sum of the coefficients [1/m^4]."""
        return self.standpipe + self.hose + self.swivel + self.kelly

    def pressure_loss(self, flow_rate, density):
        """[Pa] for flow [m^3/s] and mud density [kg/m^3]."""
        return self.coefficient * density * np.square(flow_rate)


#: The largest bit nozzle [m]: 2 in, past the 32/32 in of the largest jet nozzles made
#: (sizes run 7/32 to 32/32 in; API RP 13D).
MAX_NOZZLE_DIAMETER = 0.05


def total_flow_area(nozzle_diameters) -> float:
    """Total flow area of bit nozzles [m^2] from their diameters [m], each in
    (0, :data:`MAX_NOZZLE_DIAMETER`]."""
    d = as_array(
        "nozzle_diameters",
        nozzle_diameters,
        lo=0.0,
        lo_open=True,
        hi=MAX_NOZZLE_DIAMETER,
        unit="m",
    )
    return float(np.sum(math.pi / 4.0 * d * d))


#: The largest flow rate a circulating system is solved at [m^3/s] (12,000 L/min, several
#: times any rig's pumps).
MAX_FLOW_RATE = 0.2

#: The discharge coefficient of drilling-bit nozzles [-] (Bourgoyne et al. 1986, eq. 4.88).
NOZZLE_CD = 0.95


def bit_nozzle_pressure_drop(flow_rate, density, total_flow_area, discharge_coefficient=NOZZLE_CD):
    """Pressure drop across the bit nozzles ``rho Q^2 / (2 C_d^2 TFA^2)`` [Pa].

    Parameters
    ----------
    flow_rate : array_like
        [m^3/s].
    density : array_like
        [kg/m^3].
    total_flow_area : float
        [m^2], > 0.
    discharge_coefficient : float
        [-], in (0, 1] (0.95 for drilling-bit nozzles).
    """
    q = as_array("flow_rate", flow_rate, lo=0.0, unit="m^3/s", ndim=None)
    rho = as_array("density", density, lo=500.0, hi=3000.0, unit="kg/m^3", ndim=None)
    a = as_scalar("total_flow_area", total_flow_area, lo=0.0, lo_open=True, unit="m^2")
    cd = as_scalar("discharge_coefficient", discharge_coefficient, lo=0.0, hi=1.0, lo_open=True)
    out = rho * q * q / (2.0 * cd * cd * a * a)
    return float(out) if out.ndim == 0 else out


def _nozzle_drop(q: float, rho: float, area: float, cd: float = NOZZLE_CD) -> float:
    """:func:`bit_nozzle_pressure_drop` of floats, unchecked (the same arithmetic)."""
    return rho * q * q / (2.0 * cd * cd * area * area)


def cuttings_concentration(rop, hole_diameter, flow_rate, transport_ratio=1.0):
    """Volume fraction of cuttings in the annulus [-].

    Cuttings are made at ``ROP A_hole`` and carried at ``transport_ratio`` times the mud's
    velocity: ``phi = ROP A / (ROP A + R_t Q)`` (``R_t = 1``: no slip).

    Parameters
    ----------
    rop : array_like
        [m/s], >= 0.
    hole_diameter : float
        [m].
    flow_rate : array_like
        [m^3/s], > 0 when drilling.
    transport_ratio : float
        Cuttings velocity / mud velocity [-], in (0, 1].
    """
    r = as_array("rop", rop, lo=0.0, unit="m/s", ndim=None)
    d = as_scalar("hole_diameter", hole_diameter, lo=0.0, lo_open=True, unit="m")
    q = as_array("flow_rate", flow_rate, lo=0.0, unit="m^3/s", ndim=None)
    rt = as_scalar("transport_ratio", transport_ratio, lo=0.0, hi=1.0, lo_open=True)
    made = r * math.pi / 4.0 * d * d
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(made > 0, made / (made + rt * q), 0.0)
    return float(out) if np.ndim(out) == 0 else out


def _cuttings_phi(rop: float, hole_diameter: float, flow_rate: float, transport_ratio: float):
    """:func:`cuttings_concentration` of floats, unchecked (the same arithmetic)."""
    made = rop * math.pi / 4.0 * hole_diameter * hole_diameter
    return made / (made + transport_ratio * flow_rate) if made > 0 else 0.0


def _cuttings_head(concentration, cuttings_density, mud_density, vertical_height) -> float:
    """:func:`cuttings_hydrostatic` of floats, unchecked (the same arithmetic)."""
    return concentration * (cuttings_density - mud_density) * G * vertical_height


#: The largest volume fraction of cuttings in the annulus [-]: a packed bed of cuttings
#: (random close packing of spheres is 0.64; angular cuttings pack looser).
_PACKED = 0.6


def cuttings_hydrostatic(concentration, cuttings_density, mud_density, vertical_height):
    """Extra annular head of cuttings ``phi (rho_c - rho) g h`` [Pa] (seed 5, corrected)."""
    phi = as_array("concentration", concentration, lo=0.0, hi=_PACKED, ndim=None)
    rc = as_scalar("cuttings_density", cuttings_density, lo=1000.0, hi=5000.0, unit="kg/m^3")
    rho = as_scalar("mud_density", mud_density, lo=500.0, hi=3000.0, unit="kg/m^3")
    h = as_array("vertical_height", vertical_height, lo=0.0, unit="m", ndim=None)
    out = _cuttings_head(phi, rc, rho, h)
    return float(out) if out.ndim == 0 else out


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def _bingham_loss_scalar(geometry_pipe, q, area, dh, length, rho, eta, tau0, k):
    """One channel of :func:`drillsim.hydraulics.bingham._flow`, compiled (same equations)."""
    if q <= 0.0 or length <= 0.0:
        return 0.0, q / area, 0
    v = q / area
    re = rho * v * dh / eta
    he = rho * dh * dh * tau0 / (eta * eta)
    re_cr = 2100.0 + 7.3 * he**0.58
    if re > re_cr:
        c = 0.1 if geometry_pipe else 0.107
        lam = c * (1.46 * k / dh + 100.0 / re) ** 0.25
        tw = lam * rho * v * v / 8.0
        return 4.0 * tw * length / dh, v, 1
    if geometry_pipe:
        nom = 8.0 * eta * v / dh
        x = 4.0 / 3.0 * tau0 + nom
        if tau0 > 0.0:
            for _ in range(60):
                t4 = tau0 * tau0 * tau0 * tau0
                g = x - 4.0 / 3.0 * tau0 + t4 / (3.0 * x * x * x) - nom
                dg = 1.0 - t4 / (x * x * x * x)
                step = g / dg if dg != 0.0 else 0.0
                x = max(x - step, tau0)
                if abs(step) <= 1e-12 * x:
                    break
        tw = x
    else:
        se = tau0 * dh / (eta * v)
        if se >= 10.0:
            tw = tau0 / (1.0 - 4.0 / se * (math.sqrt(1.2 + 0.5 * se) - 1.0))
        else:
            tw = 12.0 * eta * v / dh + 1.3 * tau0
    return 4.0 * tw * length / dh, v, 0


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def circulation_kernel(
    q, rho, eta, tau0, length, pipe_id, pipe_od, hole, roughness, tj_od, tj_id, joint_length
):  # pragma: no cover - compiled
    n = length.shape[0]
    out = np.zeros((8, n))  # pipe loss, annulus loss, tj in, tj out, v pipe, v ann, regimes
    for i in range(n):
        a_in = math.pi / 4.0 * pipe_id[i] * pipe_id[i]
        a_an = math.pi / 4.0 * (hole[i] * hole[i] - pipe_od[i] * pipe_od[i])
        dpi, vi, ri = _bingham_loss_scalar(
            True, q, a_in, pipe_id[i], length[i], rho, eta, tau0, 3e-4
        )
        dpa, va, ra = _bingham_loss_scalar(
            False, q, a_an, hole[i] - pipe_od[i], length[i], rho, eta, tau0, roughness[i]
        )
        out[0, i] = dpi
        out[1, i] = dpa
        out[4, i] = vi
        out[5, i] = va
        out[6, i] = ri
        out[7, i] = ra
        if tj_od[i] > 0.0 and length[i] > 0.0:
            nj = length[i] / joint_length[i]
            tjo = min(tj_od[i], 0.999 * hole[i])
            ratio = (hole[i] ** 2 - pipe_od[i] ** 2) / (hole[i] ** 2 - tjo**2)
            out[3, i] = nj * (ratio - 1.0) ** 2 * rho * va * va
            if tj_id[i] < pipe_id[i]:
                out[2, i] = nj * ((pipe_id[i] / tj_id[i]) ** 2 - 1.0) ** 2 * rho * vi * vi
    return out


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def _block_sum(a, lo, n):  # pragma: no cover - compiled
    # numpy's pairwise summation of at most 128 values: a plain loop from 0 under 8, eight
    # interleaved partial sums combined in pairs, then the remainder
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    m = n - n % 8
    for i in range(8, m, 8):
        j = lo + i
        r0 += a[j]
        r1 += a[j + 1]
        r2 += a[j + 2]
        r3 += a[j + 3]
        r4 += a[j + 4]
        r5 += a[j + 5]
        r6 += a[j + 6]
        r7 += a[j + 7]
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    for i in range(m, n):
        res += a[lo + i]
    return res


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def pairwise_sum(a, lo, n):  # pragma: no cover - compiled
    """``numpy.add.reduce(a[lo:lo + n])`` to the last bit: numpy's pairwise summation of
    float64 (``pairwise_sum`` in numpy's ``_core/src/umath/loops_utils.h.src``: blocks of up
    to 128 values, halved above; the halving is walked with a stack of its own, as a cached
    compiled function must not call itself), for the kernels that sum their own arrays
    (tested against numpy at every length its branches cover)."""
    if n <= 128:
        return _block_sum(a, lo, n)
    los = np.empty(64, np.int64)
    ns = np.empty(64, np.int64)
    phase = np.zeros(64, np.int64)
    left = np.empty(64)
    sp = 0
    los[0], ns[0] = lo, n
    ret = 0.0
    while sp >= 0:
        first, count = los[sp], ns[sp]
        if count <= 128:
            ret = _block_sum(a, first, count)
            sp -= 1
            continue
        half = count // 2
        half -= half % 8
        if phase[sp] == 0:  # the first half
            phase[sp] = 1
            sp += 1
            los[sp], ns[sp], phase[sp] = first, half, 0
        elif phase[sp] == 1:  # the first half is in: the second
            left[sp] = ret
            phase[sp] = 2
            sp += 1
            los[sp], ns[sp], phase[sp] = first + half, count - half, 0
        else:  # both halves in
            ret = left[sp] + ret
            sp -= 1
    return ret


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def loss_sums(out):  # pragma: no cover - compiled
    """The sums of :func:`circulation_kernel`'s pipe, tool-joint-in, annulus and
    tool-joint-out losses [Pa], as numpy sums them."""
    n = out.shape[1]
    return (
        pairwise_sum(out[0], 0, n),
        pairwise_sum(out[2], 0, n),
        pairwise_sum(out[1], 0, n),
        pairwise_sum(out[3], 0, n),
    )


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def circulation_sums_kernel(
    q, rho, eta, tau0, length, pipe_id, pipe_od, hole, roughness, tj_od, tj_id, joint_length
):  # pragma: no cover - compiled
    """:func:`loss_sums` of :func:`circulation_kernel` at ``q``, without returning its array:
    what the pumps' flow search needs at each rate it tries."""
    return loss_sums(
        circulation_kernel(
            q, rho, eta, tau0, length, pipe_id, pipe_od, hole, roughness, tj_od, tj_id, joint_length
        )
    )


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def standpipe_kernel(
    q,
    rop,
    rho,
    eta,
    tau0,
    sections,
    surface_coefficient,
    nozzle_area,
    drive,
    hole_bit,
    tvd_bit,
    cuttings_density,
    transport_ratio,
):  # pragma: no cover - compiled
    """The standpipe pressure [Pa] at flow ``q`` [m^3/s] and ROP ``rop`` [m/s], term by term
    in :attr:`CirculationResult.standpipe_pressure`'s order, for a constant drive drop
    ``drive`` [Pa]. The mud: density ``rho`` [kg/m^3], plastic viscosity ``eta`` [Pa.s] and
    yield point ``tau0`` [Pa]. ``sections``: the system's eight section arrays stacked in
    :func:`circulation_kernel`'s order (length, pipe ID, pipe OD, hole, roughness, tool-joint
    OD and ID, joint length [m]). The surface lines' ``surface_coefficient`` [1/m^4], the
    nozzles' total flow area ``nozzle_area`` [m^2], the hole's diameter at the bit
    ``hole_bit`` [m] and the bit's TVD ``tvd_bit`` [m], the cuttings' density
    ``cuttings_density`` [kg/m^3] and their ``transport_ratio`` [-]. Each term is the
    arithmetic of the float helper it replaces (:class:`SurfaceEquipment`,
    :func:`_nozzle_drop`, :func:`_cuttings_phi`, :func:`_cuttings_head`), so the sum is
    ``solve(q, rop=rop, check=False)``'s to the last bit (tested): what the pumps' flow
    search evaluates at every rate it tries."""
    string, tj_in, annulus, tj_out = loss_sums(
        circulation_kernel(
            q, rho, eta, tau0, sections[0], sections[1], sections[2], sections[3],
            sections[4], sections[5], sections[6], sections[7],
        )
    )  # fmt: skip
    surface = surface_coefficient * rho * (q * q)
    bit = rho * q * q / (2.0 * NOZZLE_CD * NOZZLE_CD * nozzle_area * nozzle_area) if q > 0 else 0.0
    phi = 0.0
    if q > 0:
        made = rop * math.pi / 4.0 * hole_bit * hole_bit
        phi = made / (made + transport_ratio * q) if made > 0 else 0.0
    cut = phi * (cuttings_density - rho) * G * tvd_bit
    return string + tj_in + annulus + tj_out + surface + drive + bit + cut


@numba.njit(cache=CACHE, nogil=True, error_model="numpy", inline="always")
def _pump_margin(x, max_pressure, max_power, rop, system):  # pragma: no cover - compiled
    """The pressure left under the pumps' tighter limit at flow ``x`` [Pa]: >= 0 where it
    fits (``margin`` of :meth:`drillsim.equipment.MudPumps.limit_flow`)."""
    p = standpipe_kernel(x, rop, *system)
    return (max_pressure if x <= 0.0 else min(max_pressure, max_power / x)) - p


@numba.njit(cache=CACHE, nogil=True, error_model="numpy")
def flow_search_kernel(
    near, q, tol, max_evals, max_pressure, max_power, rop, system
):  # pragma: no cover - compiled
    """:func:`drillsim.equipment._warm_search` of the pumps' margin on this system's
    :func:`standpipe_kernel`, compiled: the largest flow in ``(0, q)`` [m^3/s] whose standpipe
    pressure fits ``max_pressure`` [Pa] and ``max_power`` [W], to ``tol`` [m^3/s], searched
    from ``near`` [m^3/s]; -1.0 where the search gives up (the caller bisects). ``system``:
    :func:`standpipe_kernel`'s arguments after the ROP, as a tuple. The same steps in the
    same order as the reference search (tested equal to the last bit)."""
    evals = 1
    g_near = _pump_margin(near, max_pressure, max_power, rop, system)
    d = 1e-4 * q
    lo, g_lo, hi, g_hi = 0.0, 0.0, 0.0, 0.0
    if g_near >= 0.0:
        lo, g_lo = near, g_near
        while True:
            x = min(lo + d, q)
            g = _pump_margin(x, max_pressure, max_power, rop, system)
            evals += 1
            if g < 0.0:
                hi, g_hi = x, g
                break
            if x >= q or evals > max_evals:
                return -1.0
            lo, g_lo, d = x, g, 8.0 * d
    else:
        hi, g_hi = near, g_near
        while True:
            x = max(hi - d, 0.0)
            g = _pump_margin(x, max_pressure, max_power, rop, system)
            evals += 1
            if g >= 0.0:
                lo, g_lo = x, g
                break
            if x <= 0.0 or evals > max_evals:
                return -1.0
            hi, g_hi, d = x, g, 8.0 * d
    side = 0
    while hi - lo > tol:
        if evals > max_evals:
            return -1.0
        x = hi - g_hi * (hi - lo) / (g_hi - g_lo)
        x = min(max(x, lo + 0.5 * tol), hi - 0.5 * tol)
        g = _pump_margin(x, max_pressure, max_power, rop, system)
        evals += 1
        if g >= 0.0:
            lo, g_lo = x, g
            if side == 1:
                g_hi *= 0.5
            side = 1
        else:
            hi, g_hi = x, g
            if side == -1:
                g_lo *= 0.5
            side = -1
    return lo


def _standpipe_sum(r) -> float:
    """The standpipe pressure [Pa] of a solution's terms, in flow order (the sum the standpipe
    gauge reads: the string and annulus hydrostatic heads balance, except for the cuttings);
    :class:`CirculationResult` and :class:`CirculationTerms` share it, so that their sums
    agree to the last bit."""
    return (
        r.string
        + r.tool_joints_in
        + r.annulus
        + r.tool_joints_out
        + r.surface
        + r.drive
        + r.bit
        + r.cuttings
    )


@dataclass(frozen=True, eq=False)
class CirculationResult:
    """The circulating pressures for one flow rate, term by term.

    Scalars [Pa]: ``string``, ``tool_joints_in``, ``annulus``, ``tool_joints_out``,
    ``surface``, ``drive`` (motor or RSS), ``bit``, ``cuttings`` (annular cuttings head),
    ``standpipe_pressure`` (their sum, as the standpipe gauge reads it: the string and annulus
    hydrostatic heads balance, except for the cuttings). Per section (surface down):
    ``md_top``, ``md_bottom`` [m], ``annular_velocity``, ``pipe_velocity`` [m/s],
    ``annulus_regime``, ``pipe_regime``, ``annulus_loss``, ``pipe_loss``,
    ``tool_joint_out_loss``, ``tool_joint_in_loss`` [Pa].
    """

    flow_rate: float
    string: float
    tool_joints_in: float
    annulus: float
    tool_joints_out: float
    surface: float
    drive: float
    bit: float
    cuttings: float
    md_top: np.ndarray
    md_bottom: np.ndarray
    tvd_top: np.ndarray
    tvd_bottom: np.ndarray
    annular_velocity: np.ndarray
    pipe_velocity: np.ndarray
    annulus_regime_code: np.ndarray
    pipe_regime_code: np.ndarray
    annulus_loss: np.ndarray
    pipe_loss: np.ndarray
    mud_density: float
    cuttings_concentration: float
    cuttings_density: float
    tool_joint_out_loss: np.ndarray = field(default_factory=lambda: np.zeros(0))
    tool_joint_in_loss: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def annulus_regime(self) -> np.ndarray:
        """``"laminar"``, ``"turbulent"`` or ``"static"`` per section, in the annulus."""
        return _regime_names(self.annulus_regime_code, self.annular_velocity)

    @property
    def pipe_regime(self) -> np.ndarray:
        """``"laminar"``, ``"turbulent"`` or ``"static"`` per section, inside the string."""
        return _regime_names(self.pipe_regime_code, self.pipe_velocity)

    standpipe_pressure = property(_standpipe_sum, doc="[Pa]")

    def breakdown(self) -> dict[str, float]:
        """Every term of the standpipe pressure [Pa], in flow order."""
        return {
            "surface equipment": self.surface,
            "inside string": self.string,
            "tool joints (inside)": self.tool_joints_in,
            "motor / RSS": self.drive,
            "bit nozzles": self.bit,
            "annulus": self.annulus,
            "tool joints (annulus)": self.tool_joints_out,
            "cuttings load": self.cuttings,
            "standpipe pressure": self.standpipe_pressure,
        }

    def annular_pressure(self, md) -> np.ndarray:
        """Circulating annular pressure at measured depths [Pa] (hydrostatic + friction + load)."""
        md = np.atleast_1d(np.asarray(md, dtype=float))
        per = self.annulus_loss + (
            self.tool_joint_out_loss if self.tool_joint_out_loss.size else 0.0
        )
        cum = np.concatenate([[0.0], np.cumsum(per)])
        edges = np.concatenate([self.md_top[:1], self.md_bottom])
        tvd_edges = np.concatenate([self.tvd_top[:1], self.tvd_bottom])
        if np.any(md < edges[0] - 1e-9) or np.any(md > edges[-1] + 1e-9):
            raise ValueError(f"md must be within [{edges[0]}, {edges[-1]}] m")
        friction = np.interp(md, edges, cum)
        tvd = np.interp(md, edges, tvd_edges)
        extra = self.cuttings_concentration * (self.cuttings_density - self.mud_density) * G
        return self.mud_density * G * tvd + friction + extra * tvd

    def ecd(self, md) -> np.ndarray:
        """Equivalent circulating density at measured depths [kg/m^3]."""
        md = np.atleast_1d(np.asarray(md, dtype=float))
        edges = np.concatenate([self.md_top[:1], self.md_bottom])
        tvd_edges = np.concatenate([self.tvd_top[:1], self.tvd_bottom])
        tvd = np.interp(md, edges, tvd_edges)
        if np.any(tvd <= 0):
            raise ValueError("ECD needs a depth below the surface (tvd > 0)")
        return self.annular_pressure(md) / (G * tvd)


class CirculationTerms:
    """The standpipe pressure's terms at one flow rate, without the per-section arrays:
    what :meth:`CirculatingSystem.terms` gives a caller that needs the pressures alone.

    Attributes, as :class:`CirculationResult`'s of the same names and to the last bit
    (tested): ``flow_rate`` [m^3/s]; ``string``, ``tool_joints_in``, ``annulus``,
    ``tool_joints_out``, ``surface``, ``drive``, ``bit``, ``cuttings`` [Pa];
    ``cuttings_concentration`` [-]; ``standpipe_pressure`` [Pa], their sum in the same order.
    """

    __slots__ = (
        "annulus",
        "bit",
        "cuttings",
        "cuttings_concentration",
        "drive",
        "flow_rate",
        "string",
        "surface",
        "tool_joints_in",
        "tool_joints_out",
    )

    def __init__(self, flow_rate, friction, drive, cuttings, cuttings_concentration):
        self.flow_rate = flow_rate
        (
            self.string,
            self.tool_joints_in,
            self.annulus,
            self.tool_joints_out,
            self.surface,
            self.bit,
        ) = friction
        self.drive = drive
        self.cuttings = cuttings
        self.cuttings_concentration = cuttings_concentration

    standpipe_pressure = property(_standpipe_sum, doc="[Pa]")

    def __repr__(self) -> str:
        return (
            f"CirculationTerms(flow_rate={self.flow_rate!r} m^3/s, "
            f"standpipe_pressure={self.standpipe_pressure:.6g} Pa)"
        )


def _regime_names(code, velocity):
    names = np.array([LAMINAR, TURBULENT])
    return np.where(velocity > 0, names[code.astype(int)], STATIC)


class CirculatingSystem:
    """A string in a hole with its mud, bit and surface lines: SPP and ECD for any flow.

    Parameters
    ----------
    survey : Survey
        Well path (for TVD).
    string : DrillString
    wellbore : Wellbore
    bit_depth : float
        [m].
    mud_density : float
        [kg/m^3].
    rheology : BinghamPlastic
    nozzle_area : float
        Total flow area of the bit [m^2].
    surface : SurfaceEquipment
    drive_pressure_drop : callable or float
        Pressure drop of the motor or RSS [Pa], a constant or ``f(flow_rate) -> Pa``.
    """

    def __init__(
        self,
        survey: Survey,
        string: DrillString,
        wellbore: Wellbore,
        bit_depth: float,
        mud_density: float,
        rheology: BinghamPlastic,
        nozzle_area: float,
        surface: SurfaceEquipment | None = None,
        drive_pressure_drop=0.0,
    ):
        self.survey = survey
        self.string = string.to_depth(bit_depth)
        self.wellbore = wellbore
        self.bit_depth = as_scalar("bit_depth", bit_depth, lo=0.0, lo_open=True, unit="m")
        self.mud_density = as_scalar("mud_density", mud_density, lo=500.0, hi=3000.0, unit="kg/m^3")
        self.rheology = rheology
        self.nozzle_area = as_scalar("nozzle_area", nozzle_area, lo=0.0, lo_open=True, unit="m^2")
        self.surface = surface or SurfaceEquipment()
        self._friction: dict = {}  # flow rate -> the kernel's losses at it (see solve)
        self._fields: dict = {}  # flow rate -> a solution's fields at it (_result_fields)
        # (drive_pressure_drop, standpipe_kernel's constants), at first use
        self._standpipe_args: tuple | None = None
        self.drive_pressure_drop = drive_pressure_drop
        self._build_sections()

    def _build_sections(self):
        bd = self.bit_depth
        cuts = {0.0, bd}
        cuts |= {bd - b for b in self.string.boundaries[:-1] if 0.0 < bd - b < bd}
        cuts |= {s.bottom for s in self.wellbore.sections if 0.0 < s.bottom < bd}
        edges = np.array(sorted(cuts))
        top, bottom = edges[:-1], edges[1:]
        mid = 0.5 * (top + bottom)
        idx = np.clip(
            np.searchsorted(self.string.boundaries, bd - mid), 0, len(self.string.components) - 1
        )
        comps = [self.string.components[i] for i in idx]
        self.md_top, self.md_bottom = top, bottom
        # The bit's own bore and junk slots belong to the nozzle pressure drop: its section
        # carries no pipe or annular friction here.
        is_bit = np.array([c.kind == "bit" for c in comps])
        self.length = np.where(is_bit, 0.0, bottom - top)
        self.pipe_od = np.array([c.od for c in comps])
        self.pipe_id = np.array([c.id for c in comps])
        self.tj_od = np.array([c.tool_joint_od or 0.0 for c in comps])
        self.tj_id = np.array(
            [(c.tool_joint_id or c.id) if c.tool_joint_od else c.id for c in comps]
        )
        self.joint_length = np.array([c.joint_length for c in comps])
        self.hole = self.wellbore.diameter_at(mid)
        cased = self.wellbore.cased_at(mid)
        self.roughness = np.where(cased, ROUGHNESS_CASED, ROUGHNESS_OPEN)
        s_end = float(self.survey.md[-1])
        md_edges = np.clip(edges, self.survey.md[0], s_end)
        tvd = self.survey.interpolate(md_edges).tvd
        # below the last station, straight on at the last inclination
        beyond = edges - md_edges
        tvd = tvd + beyond * math.cos(math.radians(float(self.survey.inc[-1])))
        self.tvd_edges = tvd
        self.pipe_od = np.where(is_bit, 0.5 * self.hole, self.pipe_od)
        self.pipe_id = np.where(is_bit, 0.25 * self.hole, self.pipe_id)
        self.tj_od = np.where(is_bit, 0.0, self.tj_od)
        if np.any(self.pipe_od >= self.hole):
            k = int(np.flatnonzero(self.pipe_od >= self.hole)[0])
            raise ValueError(
                f"string od {self.pipe_od[k]} m fills the hole ({self.hole[k]} m) "
                f"at md {mid[k]:.1f} m: no annulus to circulate through"
            )
        # the sections in circulation_kernel's order, one array for standpipe_kernel
        self._sections = np.ascontiguousarray(np.vstack(self._section_arrays()), dtype=float)

    def _section_arrays(self) -> tuple:
        """The sections' arrays in :func:`circulation_kernel`'s order: length [m], pipe ID,
        pipe OD, hole [m], roughness [m], tool-joint OD and ID [m], joint length [m]."""
        return (
            self.length,
            self.pipe_id,
            self.pipe_od,
            self.hole,
            self.roughness,
            self.tj_od,
            self.tj_id,
            self.joint_length,
        )

    def tripping_sections(self, shoe_md: float) -> list[tuple[float, float, float, float, bool]]:
        """The annulus as surge and swab see it, surface down (a
        :class:`~drillsim.hydraulics.TrippingCase`'s ``sections``).

        Each section with pipe in it: ``(length [m], hole diameter [m], pipe OD [m], pipe ID
        [m], above_shoe)``, ``above_shoe`` when the section ends at or above ``shoe_md`` [m].
        """
        return [
            (
                float(self.length[i]),
                float(self.hole[i]),
                float(self.pipe_od[i]),
                float(self.pipe_id[i]),
                bool(self.md_bottom[i] <= shoe_md + 1e-9),
            )
            for i in range(len(self.length))
            if self.length[i] > 0
        ]

    def _kernel_args(self, q: float) -> tuple:
        """:func:`circulation_kernel`'s arguments at flow ``q``."""
        rh = self.rheology
        return (q, self.mud_density, rh.plastic_viscosity, rh.yield_point, *self._section_arrays())

    def _friction_at(self, q: float, out=None):
        """The sums of the kernel's losses at flow ``q``, the surface equipment's and the
        nozzles' [Pa], computed once per flow rate: ``(string, tool_joints_in, annulus,
        tool_joints_out, surface, bit)``. ``out``: the kernel's array at ``q``, when the
        caller has it, summed instead of running the kernel again."""
        hit = self._friction.get(q)
        if hit is None:
            rho = self.mud_density
            # the section losses' sums as numpy sums them, without the array (a pump search
            # tries new rates every step), and the nozzles' drop is bit_nozzle_pressure_drop's
            # arithmetic on floats (both tested equal)
            sums = circulation_sums_kernel(*self._kernel_args(q)) if out is None else loss_sums(out)
            hit = (
                *sums,
                float(self.surface.pressure_loss(q, rho)),
                _nozzle_drop(q, rho, self.nozzle_area) if q > 0 else 0.0,
            )
            if len(self._friction) >= _FRICTION_RATES:
                self._friction.clear()
            self._friction[q] = hit
        return hit

    def _result_fields(self, q: float) -> dict:
        """The fields of a solution at flow ``q`` that follow from the flow alone, which
        every solve at this rate shares (solve adds the four that follow the ROP and the
        drive's load); built once per rate that is solved, not per rate a pump search tries."""
        fields = self._fields.get(q)
        if fields is None:
            out = circulation_kernel(*self._kernel_args(q))  # the sections' arrays
            string, tj_in_sum, annulus, tj_out_sum, surface, bit = self._friction_at(q, out)
            fields = {
                "string": string,
                "tool_joints_in": tj_in_sum,
                "annulus": annulus,
                "tool_joints_out": tj_out_sum,
                "surface": surface,
                "bit": bit,
                "md_top": self.md_top,
                "md_bottom": self.md_bottom,
                "tvd_top": self.tvd_edges[:-1],
                "tvd_bottom": self.tvd_edges[1:],
                "annular_velocity": out[5],
                "pipe_velocity": out[4],
                "annulus_regime_code": out[7],
                "pipe_regime_code": out[6],
                "annulus_loss": out[1],
                "pipe_loss": out[0],
                "mud_density": self.mud_density,
                "tool_joint_out_loss": out[3],
                "tool_joint_in_loss": out[2],
            }
            if len(self._fields) >= _FRICTION_RATES:
                self._fields.clear()
            self._fields[q] = fields
        return fields

    def terms(
        self,
        flow_rate: float,
        *,
        rop: float = 0.0,
        cuttings_density: float = 2600.0,
        check: bool = True,
    ) -> CirculationTerms:
        """The standpipe pressure's terms at a flow rate [m^3/s] and ROP [m/s].

        ``solve(flow_rate, rop=rop, check=check)``'s scalars, the same numbers to the last
        bit, without the sections' arrays and the 25-field result: the simulator's per-step
        call (``check=False``, its arguments already checked), where a pump-limited flow is
        a new rate every step. The friction of a rate is kept as :meth:`solve` keeps it.
        ``check`` refuses what :meth:`solve` refuses: a flow rate outside
        ``[0, MAX_FLOW_RATE]`` and cuttings the flow cannot carry.
        """
        q = (
            as_scalar("flow_rate", flow_rate, lo=0.0, hi=MAX_FLOW_RATE, unit="m^3/s")
            if check
            else flow_rate
        )
        drive, phi, cut = self._load_terms(q, rop, cuttings_density, 1.0, check)
        return CirculationTerms(q, self._friction_at(q), drive, cut, phi)

    def standpipe_pressure(
        self, flow_rate: float, *, rop: float = 0.0, cuttings_density: float = 2600.0
    ) -> float:
        """The standpipe pressure [Pa] at a flow rate [m^3/s] and ROP [m/s], unchecked.

        What ``solve(flow_rate, rop=rop, check=False).standpipe_pressure`` gives, term by term
        in the same order, without building the result: the pumps' flow search calls it.
        """
        q = flow_rate
        args = self._kernel_constants()
        if args:
            # one compiled call at a rate the search has not tried: nothing kept per rate
            # floats: an int would compile the kernel again for its type
            return standpipe_kernel(float(q), float(rop), *args, float(cuttings_density), 1.0)
        string, tj_in_sum, annulus, tj_out_sum, surface, bit = self._friction_at(q)
        drive, _, cut = self._load_terms(q, rop, cuttings_density, 1.0, False)
        return string + tj_in_sum + annulus + tj_out_sum + surface + drive + bit + cut

    def flow_search(self, rop: float = 0.0, cuttings_density: float = 2600.0):
        """The pumps' warm flow search on this system, compiled, or None where
        :func:`standpipe_kernel` does not apply (a drive drop that follows the flow).

        A callable ``search(near, q, tol, max_evals, max_pressure, max_power)`` for
        :meth:`drillsim.equipment.MudPumps.limit_flow`: the largest flow [m^3/s] in ``(0, q)``
        that fits, or None where the search gives up -- what the reference search gives with
        ``standpipe_pressure(x, rop=rop)`` as the pressure, to the last bit (tested).
        """
        consts = self._kernel_constants()
        if not consts:
            return None

        system = (*consts, float(cuttings_density), 1.0)
        rop = float(rop)

        def search(near, q, tol, max_evals, max_pressure, max_power):
            found = flow_search_kernel(
                float(near), float(q), float(tol), int(max_evals), float(max_pressure),
                float(max_power), rop, system,
            )  # fmt: skip
            return None if found < 0.0 else found

        return search

    def _kernel_constants(self) -> tuple:
        """:func:`standpipe_kernel`'s arguments after the ROP, up to the cuttings density;
        empty when the kernel does not apply: a drive whose drop follows the flow (a motor's
        callable) or surface equipment of another kind. Taken once, and again when
        ``drive_pressure_drop`` has been set since."""
        drive = self.drive_pressure_drop
        kept = self._standpipe_args
        if kept is not None and kept[0] is drive:
            return kept[1]
        consts = ()
        if type(self.surface) is SurfaceEquipment and not callable(drive):
            rh = self.rheology
            consts = (
                self.mud_density,
                rh.plastic_viscosity,
                rh.yield_point,
                self._sections,
                self.surface.coefficient,
                self.nozzle_area,
                float(drive),
                float(self.hole[-1]),
                max(float(self.tvd_edges[-1]), 0.0),
            )
        self._standpipe_args = (drive, consts)
        return consts

    def _load_terms(self, q, rop, cuttings_density, transport_ratio, check):
        """What changes every call at a flow: the drive's drop [Pa] (a motor's follows its
        load), the cuttings concentration [-] and their head [Pa] (they follow the ROP)."""
        drive = (
            self.drive_pressure_drop(q)
            if callable(self.drive_pressure_drop)
            else float(self.drive_pressure_drop)
        )
        tvd_bit = max(float(self.tvd_edges[-1]), 0.0)
        d_hole = float(self.hole[-1])
        if check:
            phi = cuttings_concentration(rop, d_hole, q, transport_ratio) if q > 0 else 0.0
            if phi > _PACKED:
                raise ValueError(
                    f"flow_rate {q * 6e4:.1f} L/min cannot carry the cuttings of a ROP of "
                    f"{rop * 3600.0:.1f} m/h: they would fill {phi:.0%} of the annulus, over "
                    f"the {_PACKED:.0%} of a packed bed; raise the flow or lower the ROP"
                )
            cut = cuttings_hydrostatic(phi, cuttings_density, self.mud_density, tvd_bit)
        else:
            phi = _cuttings_phi(rop, d_hole, q, transport_ratio) if q > 0 else 0.0
            cut = _cuttings_head(phi, cuttings_density, self.mud_density, tvd_bit)
        return float(drive), phi, float(cut)

    def solve(
        self,
        flow_rate: float,
        *,
        rop: float = 0.0,
        cuttings_density: float = 2600.0,
        transport_ratio: float = 1.0,
        check: bool = True,
    ) -> CirculationResult:
        """Every circulating pressure for a flow rate [m^3/s] (and the cuttings of a ROP [m/s]).

        The friction of a flow rate is computed once and kept (the system is rebuilt when the
        hole or the string changes); the cuttings, the ROP's, and the drive's pressure drop, a
        motor's load's, are computed every call. ``check=False`` skips the argument checks for
        a caller that has made them (the simulator's per-step call).
        """
        q = (
            as_scalar("flow_rate", flow_rate, lo=0.0, hi=MAX_FLOW_RATE, unit="m^3/s")
            if check
            else flow_rate
        )
        fields = self._result_fields(q)
        drive, phi, cut = self._load_terms(q, rop, cuttings_density, transport_ratio, check)
        # built from the fields this flow rate shares, without the frozen dataclass's
        # __init__ (24 object.__setattr__ calls, 3 % of a step): the same values, field by
        # field, as CirculationResult(**...) would hold (tested)
        res = object.__new__(CirculationResult)
        res.__dict__.update(
            fields,
            flow_rate=q,
            drive=float(drive),
            cuttings=float(cut),
            cuttings_concentration=float(phi),
            cuttings_density=float(cuttings_density),
        )
        return res
