"""A parallelogram -- two parallel bars with spherical ends between rigid cross-bars (the Delta's
and the Orthoglide's) -- as one part of a serial chain, in closed form.

The bars run from their proximal joints A1, A2 (on the body before) by the same vector l u
(|u| = 1, length l) to their distal joints B1 = A1 + l u, B2 = A2 + l u (on the body after).
A bar between two spherical joints carries only its axial force, with stiffness
k_i = 1 / int_0^l dx / (n E A(x)); so the distal cross-bar is held by two line forces along u
through B1 and B2.  With d = A2 - A1, D = |d x u| the distance between the bars' lines,
n = d x u / D the normal to the parallelogram's plane, m = u x n, and the centre
c = (k1 B1 + k2 B2) / (k1 + k2), those two forces are

- a force along u through c, stiffness k_u = k1 + k2 (the bars pulled together), and
- a couple about n, stiffness k_n = k1 k2 D^2 / (k1 + k2) (one bar pulled, the other pushed),

uncoupled (sum_i k_i s_i = 0 for the bars' offsets s_i from c along m), and the cross-bar moves
freely in the four other directions: translations along n and m, rotations about u and m (its
parallelogram motion and its spin about its own line).  As a part of a chain that is

    C_pa = (1 / k_u) (u, 0)(u, 0)^T + (1 / k_n) xi_n xi_n^T,   xi_n = (n x (E - c), n),

with the four free unit twists (n, 0), (m, 0), (u x (E - c), u), (m x (E - c), m) as passive
ones -- the reduction of :mod:`analytic.spatial.chains` then gives its stiffness
K_pa = sum_i k_i zeta_i zeta_i^T, zeta_i = (u, (B_i - E) x u), the two bars' line wrenches
(Pashkevich, Chablat, Wenger 2009 model the Orthoglide's parallelograms by the same two
constraint wrenches).  The bars' bending and the cross-bars' compliance do not enter (ideal
spherical joints, rigid cross-bars).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .description import SpaceBar
from .screws import prismatic_twist, revolute_twist


@dataclass(frozen=True)
class Parallelogram:
    """Two bars ``bars`` (SpaceBar, SpaceBar: only their area laws enter) from their proximal
    joints ``first``, ``second`` ((n, 3) or (3,), m) along the same ``rod`` vector ((n, 3) or
    (3,), m: from a proximal joint to its distal one)."""

    bars: tuple[SpaceBar, SpaceBar]
    first: ArrayLike
    second: ArrayLike
    rod: ArrayLike

    def geometry(self, n: int) -> dict[str, NDArray]:
        """u, n, m (n, 3) unit; c (n, 3) m; k_u (n,) N/m, k_n (n,) N m/rad."""
        A1, A2, rod = (np.broadcast_to(np.asarray(v, dtype=float), (n, 3)) for v in (self.first, self.second,
                                                                                      self.rod))
        length = np.linalg.norm(rod, axis=1)
        u = rod / length[:, None]
        normal = np.cross(A2 - A1, u)
        D = np.linalg.norm(normal, axis=1)
        if np.any(~(D > 1e-9 * length)):
            raise ValueError("a parallelogram's two bars lie on one line (their distance is 0): it holds no "
                             "rotation -- give the cross-bars a length across the bars")
        k1, k2 = (1.0 / c for c in self.bar_compliances(length))
        normal = normal / D[:, None]
        centre = (k1[:, None] * A1 + k2[:, None] * A2) / (k1 + k2)[:, None] + rod
        return {"u": u, "n": normal, "m": np.cross(u, normal), "c": centre, "k_u": k1 + k2,
                "k_n": k1 * k2 * D**2 / (k1 + k2)}

    def bar_compliances(self, length: NDArray) -> tuple[NDArray, NDArray]:
        """The two bars' axial compliances (n,) m/N at rod lengths ``length`` (n,) m."""
        return tuple(bar.axial_compliance(length) for bar in self.bars)

    def compliance(self, at: NDArray) -> NDArray:
        """(n, 6, 6) C_pa at ``at`` (n, 3) (the module docstring)."""
        g = self.geometry(len(at))
        pull, turn_ = prismatic_twist(g["u"]), revolute_twist(g["c"], g["n"], at)
        return (pull[:, :, None] * pull[:, None, :] / g["k_u"][:, None, None]
                + turn_[:, :, None] * turn_[:, None, :] / g["k_n"][:, None, None])

    def twists(self, at: NDArray) -> NDArray:
        """(n, 6, 4) the cross-bar's free unit twists at ``at`` (n, 3)."""
        g = self.geometry(len(at))
        cols = [prismatic_twist(g["n"]), prismatic_twist(g["m"]), revolute_twist(g["c"], g["u"], at),
                revolute_twist(g["c"], g["m"], at)]
        return np.stack(cols, axis=2)
