"""The FE tangent stiffness at P of a machine of lower mobility (3-PRS, Delta, Tricept) at its
loaded state, and the linearized buckling factor of its frame -- the lower-mobility frames
(:mod:`compare.models.lower_frame`) through the same functions as the full-mobility ones
(:mod:`compare.models.loaded_fem`): the frame under the case's wrench at P alone, solved to
second order (K + K_G(N), N the converged axial forces) or, ``second_order=False``, with the
linear solve's forces in K + K_G, the rigid links' geometric term added from their forces
(:func:`~compare.models.loaded_fem.rigid_link_geometric`), condensed at P.

A frame with loops of rigid parts (a loop-closure MPC, :mod:`compare.models.lower_frame_loops`:
a rigid bar of a 3-PRS, rigid cross-bars in a Delta's parallelograms with rigid rods) is refused
by a ValueError: its closing equations are general MPCs, not rigid links, and would miss the
geometric term of the links they stand for.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from compare.models.loaded_fem import condensed_at, frame_buckling_factor, tangent_solution
from compare.models.lower_frame import build_lower_frame


def _frame(machine, config, index: int, elements: int):
    frame = build_lower_frame(machine, config, index, elements)
    if frame.loops:
        raise ValueError(f"pose #{index}: the FE frame closes {frame.loops} loop(s) of rigid parts by general MPCs, "
                         "which carry no geometric stiffness: the loaded FE model needs every loop to hold a "
                         "compliant part (give the rigid parts' sections)")
    return frame


def lower_fem_loaded(machine, config, wrench, elements: int = 1, second_order: bool = True) -> dict[str, NDArray]:
    """The FE's loaded state at every pose of ``config`` under ``wrench`` (6,) or (n, 6) at P.

    Returns
    -------
    dict: ``stiffness`` (n, 6, 6) the tangent at P (N/m, N/rad, N m/rad; dx .. rz, ground
    axes); ``displacement`` (n, 6) P's deflection of that solve (m, rad).  Raises ValueError on a
    frame with loops of rigid parts (module docstring), fem's SolveError where it does.
    """
    n = len(config.poses)
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (n, 6))
    out = {"stiffness": np.empty((n, 6, 6)), "displacement": np.empty((n, 6))}
    for index in range(n):  # one frame per pose (0.05 - 0.3 s)
        frame = _frame(machine, config, index, elements)
        P = frame.platform
        loads = np.zeros(frame.model.n_dof)
        loads[6 * P: 6 * P + 6] = W[index]
        sol = tangent_solution(frame.model, loads, second_order)
        out["stiffness"][index] = condensed_at(sol, P, 6)
        out["displacement"][index] = sol.u[0, P]
    return out


def lower_fem_buckling(machine, config, wrench, elements: int = 1) -> NDArray[np.float64]:
    """(n,) the lowest positive linearized buckling factor of the frame at every pose under
    ``wrench`` at P (:func:`~compare.models.loaded_fem.frame_buckling_factor`: members' K_G and
    the rigid links' term); NaN where nothing compressed buckles."""
    n = len(config.poses)
    W = np.broadcast_to(np.asarray(wrench, dtype=float), (n, 6))
    out = np.full(n, np.nan)
    for index in range(n):
        frame = _frame(machine, config, index, elements)
        factor = frame_buckling_factor(frame.model, frame.platform, W[index])
        out[index] = np.nan if factor is None else factor
    return out
