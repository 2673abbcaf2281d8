"""Torsional models built from a drill-string description (the mechanics module's).

- :func:`two_dof_model`: the seed's 2-DOF model exactly as written (seed 3.3; Cesar & Andrade
  2013): drill pipe and BHA inertias ``J = rho I L`` with ``I = pi/32 (OD^4 - ID^4)``, one
  spring ``k = G I_1 / L_1`` with ``G = E / (2 (1 + nu))``, mud damping ``C = D_r L`` and
  structural damping ``C_s = 2 xi sqrt(k J_1)``, ``xi = 0.02``.
- :func:`lumped_model`: the n-DOF chain -- the string cut into elements, each element's inertia
  split between its two end nodes, springs ``G I_p / l`` of each element (in series where an
  element spans components), and the BHA below the last pipe element lumped with the bit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drillsim._validate import as_scalar
from drillsim.drillstring import DrillString

__all__ = ["TorsionalModel", "lumped_model", "two_dof_model"]

#: The seed's structural damping ratio [-].
STRUCTURAL_DAMPING_RATIO = 0.02


@dataclass(frozen=True, eq=False)
class TorsionalModel:
    """Inertias, stiffnesses and dampings of a torsional chain (for simulate_torsional).

    ``inertia`` [kg.m^2] per node (node 0 at the top), ``stiffness`` [N.m/rad] per spring
    (spring 0 to the top drive), ``damping`` [N.m.s/rad] per node to the hole,
    ``structural_damping`` [N.m.s/rad] per spring, ``depth`` [m] of each node.
    """

    inertia: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    structural_damping: np.ndarray
    depth: np.ndarray
    contact_torque: np.ndarray | None = None

    @property
    def n_nodes(self) -> int:
        return int(self.inertia.size)

    def with_contact(self, torque_drag_result) -> TorsionalModel:
        """The same chain with the wall's contact torque from a rotating T&D result.

        Each course's friction torque ``mu N r`` -- the torque increment of the soft-string
        result between its two stations -- goes to the node nearest the course's middle, so
        that the chain carries, in sum, the off-bottom rotating torque of the T&D model.
        """
        md = np.asarray(torque_drag_result.md)
        inc = -np.diff(np.asarray(torque_drag_result.torque))  # torque grows upwards
        mid = 0.5 * (md[1:] + md[:-1])
        node = np.abs(mid[:, None] - self.depth[None, :]).argmin(axis=1)
        m = np.zeros_like(self.inertia)
        np.add.at(m, node, np.maximum(inc, 0.0))
        return TorsionalModel(
            self.inertia, self.stiffness, self.damping, self.structural_damping, self.depth, m
        )

    def simulate(self, surface, bit, duration, dt=None, **kwargs):
        """:func:`~drillsim.dynamics.simulate_torsional` on this chain (with its contacts)."""
        from drillsim.dynamics.torsional import simulate_torsional

        if self.contact_torque is not None and "contact_torque" not in kwargs:
            kwargs["contact_torque"] = self.contact_torque
        return simulate_torsional(
            self.inertia,
            self.stiffness,
            self.damping,
            surface,
            bit,
            duration,
            dt,
            structural_damping=self.structural_damping,
            **kwargs,
        )


def _split(string: DrillString, bit_depth: float):
    s = string.to_depth(bit_depth)
    comps = s.components
    bha = [c for c in comps[:-1]]
    pipe = comps[-1]
    return s, bha, pipe


#: Default mud damping per length [N.m.s/rad per m]: the order of field-fitted values for a
#: water-based mud around 5 in pipe; calibrate it to the rig's torque and RPM records.
MUD_DAMPING = 0.1


def two_dof_model(
    string: DrillString,
    bit_depth: float,
    mud_damping: float = MUD_DAMPING,
    xi: float = STRUCTURAL_DAMPING_RATIO,
) -> TorsionalModel:
    """The seed's 2-DOF model of the string with the bit at ``bit_depth`` [m].

    The seed's equations, with ``phi_1`` the BHA (bit) angle and ``phi_2`` the drill-pipe top::

        [J2 0; 0 J1] [phi1''; phi2''] + [C1+Cs, -Cs; -Cs, C2+Cs] [phi1'; phi2']
            + [k -k; -k k] [phi1; phi2] = [-T1; T2]

    returned in the chain convention of :func:`~drillsim.dynamics.simulate_torsional` -- node 0
    the drill pipe (``J1``, damping ``C2``), node 1 the BHA (``J2``, damping ``C1``), spring 0
    rigid (``inf``: the surface torque ``T2`` acts on ``J1``), spring 1 ``k`` with structural
    damping ``Cs``; ``T1`` is the bit's friction law.

    Parameters
    ----------
    string : DrillString
        Its top component is the drill pipe; everything below is the BHA.
    bit_depth : float
        [m].
    mud_damping : float
        ``D_r``, mud damping per length [N.m.s/rad per m], >= 0.
    xi : float
        Structural damping ratio [-] (the seed: 0.02).
    """
    _, bha, pipe = _split(string, bit_depth)
    dr = as_scalar("mud_damping", mud_damping, lo=0.0, unit="N.m.s/rad/m")
    xi = as_scalar("xi", xi, lo=0.0, hi=1.0)
    l1 = pipe.length
    j1 = pipe.material.density * pipe.polar_moment * l1
    j2 = sum(c.material.density * c.polar_moment * c.length for c in bha) if bha else 1e-6
    l2 = sum(c.length for c in bha)
    k = pipe.material.shear_modulus * pipe.polar_moment / l1
    cs = 2.0 * xi * math.sqrt(k * j1)
    return TorsionalModel(
        inertia=np.array([j1, j2]),
        stiffness=np.array([np.inf, k]),
        damping=np.array([dr * l1, dr * l2]),
        structural_damping=np.array([0.0, cs]),
        depth=np.array([0.0, bit_depth]),
    )


def lumped_model(
    string: DrillString,
    bit_depth: float,
    n_elements: int = 20,
    mud_damping: float = MUD_DAMPING,
    xi: float = STRUCTURAL_DAMPING_RATIO,
    top_drive_stiffness: float = np.inf,
) -> TorsionalModel:
    """An n-DOF lumped chain of the string with the bit at ``bit_depth`` [m].

    The drill pipe (top component) is cut into ``n_elements`` equal elements; the BHA below it
    is one rigid body lumped with the last node (its torsional stiffness is hundreds of times
    the pipe's). Node i sits at the bottom of element i; each element's inertia
    ``rho I_p l`` is shared half-and-half by its end nodes; mud damping ``D_r l`` likewise;
    spring i is the element ``G I_p / l`` with structural damping ``2 xi sqrt(k J_element)``.

    Parameters
    ----------
    n_elements : int
        Number of pipe elements (= nodes), >= 1.
    top_drive_stiffness : float
        Spring 0, from the top drive to node 0 [N.m/rad]; ``inf``: node 0 is the top of the
        pipe, turned by the top drive directly.
    """
    if not isinstance(n_elements, (int, np.integer)) or n_elements < 1:
        raise ValueError(f"n_elements must be an integer >= 1, got {n_elements!r}")
    _, bha, pipe = _split(string, bit_depth)
    dr = as_scalar("mud_damping", mud_damping, lo=0.0, unit="N.m.s/rad/m")
    xi = as_scalar("xi", xi, lo=0.0, hi=1.0)
    n = int(n_elements)
    le = pipe.length / n
    je = pipe.material.density * pipe.polar_moment * le
    ke = pipe.material.shear_modulus * pipe.polar_moment / le
    # node 0 is the top of the pipe (with a rigid top drive) and nodes 1..n the element ends
    inertia = np.full(n + 1, je)
    inertia[0] = inertia[-1] = je / 2.0
    j_bha = sum(c.material.density * c.polar_moment * c.length for c in bha)
    inertia[-1] += j_bha
    damping = np.full(n + 1, dr * le)
    damping[0] = damping[-1] = dr * le / 2.0
    damping[-1] += dr * sum(c.length for c in bha)
    stiffness = np.concatenate([[top_drive_stiffness], np.full(n, ke)])
    cs = np.concatenate([[0.0], np.full(n, 2.0 * xi * math.sqrt(ke * je))])
    depth = np.concatenate([np.linspace(0.0, pipe.length, n + 1)[:-1], [bit_depth]])
    return TorsionalModel(inertia, stiffness, damping, cs, depth)
