"""Natural frequencies and mode shapes of a space frame: the plane solver's eigen solution
(:func:`fem.modal.constrained_modes`: exact constraints, the mechanism verdict, the massless DOFs
condensed) with the space mass (:mod:`fem.space.mass`) and stiffness."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..assembly import assemble
from ..checks import space_frame_model, whole
from ..constraints import model_equations
from ..dofs import element_dofs
from ..errors import ModelError
from ..modal import constrained_modes
from .assembly import balanced_stiffness_matrix, stiffness_matrix
from .dofs import DOF_NAMES, DOFS_PER_NODE
from .mass import beam_masses, point_mass


@dataclass(frozen=True)
class SpaceModalSolution:
    """The lowest modes of a space frame.

    Attributes
    ----------
    frequencies : (k,) ndarray     Hz, ascending
    omega : (k,) ndarray           rad/s
    shapes : (k, n_nodes, 6) ndarray    mass-normalized (phi^T M phi = 1)
    effective_mass : (k, 6) ndarray     (phi^T M r)^2 for the rigid motions r along x, y, z (kg)
                                        and about the global x, y, z axes through the origin (kg m^2)
    total_mass : (6,) ndarray           r^T M r of the same motions
    note : str                          why fewer modes than asked (with ``clip``), else ""
    """

    model: object
    frequencies: NDArray[np.float64]
    omega: NDArray[np.float64]
    shapes: NDArray[np.float64]
    effective_mass: NDArray[np.float64]
    total_mass: NDArray[np.float64]
    mass: str
    requested: int
    note: str = ""


def mass_matrix(model, lumped: bool = False, rotary_inertia: bool = False, beams=None):
    """The global mass matrix (n_dof, n_dof) of the beams' densities and the point masses."""
    if beams is None:
        _, beams, _ = stiffness_matrix(model)
    groups = [(beam_masses(model, beams, lumped, rotary_inertia), beams.dofs)]
    if model.masses:
        nodes = np.array(sorted(model.masses), dtype=int)
        groups.append((np.stack([point_mass(model.masses[n]) for n in nodes]), element_dofs(nodes[:, None],
                                                                                            DOFS_PER_NODE)))
    return assemble(model.n_dof, *groups)


def rigid_motions(nodes: NDArray) -> NDArray[np.float64]:
    """(n_dof, 6) unit rigid-body motions: translations along x, y, z and small rotations about
    the global axes through the origin (u = e x X, r = e)."""
    X = np.asarray(nodes, dtype=float).reshape(-1, 3)
    r = np.zeros((len(X), 6, 6))
    for k in range(3):
        e = np.eye(3)[k]
        r[:, :3, k] = e
        r[:, :3, 3 + k] = np.cross(e, X)
        r[:, 3 + k, 3 + k] = 1.0
    return r.reshape(-1, 6)


def modal(model, n_modes: int = 6, mass: str = "consistent", rotary_inertia: bool = False,
          clip: bool = False) -> SpaceModalSolution:
    """The lowest ``n_modes`` modes of a space model (as :func:`fem.modal.modal` in the plane).

    Raises
    ------
    MechanismError
        The stiffness is singular.
    ModelError
        No mass at all, or (without ``clip``) fewer finite modes than asked.
    """
    space_frame_model(model)
    n_modes = whole(n_modes, "n_modes", minimum=1)
    if mass not in ("consistent", "lumped"):
        raise ModelError(f"modal: mass must be 'consistent' or 'lumped', got {str(mass)[:40]!r}")
    K, beams, _ = stiffness_matrix(model)
    M = mass_matrix(model, mass == "lumped", rotary_inertia, beams)
    equations, owners = model_equations(model)
    omega, U, asked, note = constrained_modes(
        model, K, M, equations, owners, n_modes, clip, DOF_NAMES, balanced_stiffness_matrix,
        "modal: the model has no mass: give its sections a density (SpaceSection(rho=...)) or add point masses "
        "(SpaceFrameModel.add_mass)")
    r = rigid_motions(model.nodes)
    gamma = U.T @ (M @ r)
    return SpaceModalSolution(model=model, frequencies=omega / (2 * np.pi), omega=omega,
                              shapes=U.T.reshape(len(omega), model.n_nodes, 6), effective_mass=gamma**2,
                              total_mass=np.einsum("ik,ik->k", r, M @ r), mass=mass, requested=asked, note=note)
