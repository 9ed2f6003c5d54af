"""Natural frequencies and mode shapes of a frame model.

The generalized eigenproblem K_r phi = omega^2 M_r phi on the constrained system (K_r = T^T K T,
M_r = T^T M T, :mod:`fem.constraints`), so masses on the slave nodes of rigid links and joints
are kept.  It is solved in its inverse form, K_r^-1 M_r phi = mu phi with mu = 1 / omega^2 (the
lowest modes are the largest mu): symmetric as R^-T M_r R^-1 (K_r = R^T R, Cholesky) on a dense
matrix for small models, by shift-invert Lanczos at sigma = 0 (scipy's eigsh: one sparse LU of
K_r, memory linear in the mesh) for large ones.  The form stays exact as an inertia goes to zero:
a massless DOF (a lumped matrix's rotations, a point mass without J, a platform of J = 1e-16) has
mu -> 0 -- its mode goes to infinite frequency, and the others converge to those with that DOF
statically condensed -- where omega^2 = eig(M^-1 K) would lose every digit of the lowest modes
to the largest.  A mode whose mu is below :data:`MODE_RESOLUTION` of the largest has no digits
left (an inertia ~1e-13 of the others, or none): it is not returned, and
:attr:`ModalSolution.note` says so.  The stiffness is judged first (:mod:`fem.stability`): a
mechanism is refused, naming its DOFs, as in a static solve.

Mode shapes are mass-normalized (phi^T M phi = 1, so phi^T K phi = omega^2); the effective
mass of mode k along a direction r (a rigid translation of every node along y or z, or a
rotation about the origin) is (phi_k^T M r)^2: kg, or kg m^2 for the rotation; over all modes
they sum to the mass that moves with the ground motion r.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from . import constraints as cons
from .assembly import assemble, balanced_stiffness_matrix, stiffness_matrix
from .checks import frame_model, whole
from .dofs import DOF_NAMES, DOFS_PER_NODE, element_dofs
from .errors import ModelError
from .lazy import sp

DENSE_LIMIT = 1500
"""Reduced DOFs up to which the eigenproblem is solved densely (Cholesky and scipy.linalg.eigh);
beyond, sparse shift-invert Lanczos (scipy.sparse.linalg.eigsh, memory linear in the mesh)."""
MODE_RESOLUTION = 1.0e-12
"""A mode whose 1 / omega^2 is below this fraction of the lowest mode's has too few digits left
(and a massless direction has exactly 0): it is left out, and the solution's note says why."""


@dataclass(frozen=True)
class ModalSolution:
    """The lowest modes of a model.

    Attributes
    ----------
    model : FrameModel
    frequencies : (n,) ndarray        Hz, ascending
    omega : (n,) ndarray              rad/s
    shapes : (n, n_nodes, 3) ndarray  mass-normalized mode shapes (u_y, u_z, theta_x)
    effective_mass : (n, 3) ndarray   kg, kg, kg m^2: along y, along z, about the origin (x)
    total_mass : (3,) ndarray         phi-independent r^T M r of the three directions
    mass : str                        "consistent" or "lumped"
    requested : int                   modes asked (``len(frequencies)`` may be fewer, see ``note``)
    note : str                        why fewer modes than asked were returned ("" when none)
    """

    model: object
    frequencies: NDArray[np.float64]
    omega: NDArray[np.float64]
    shapes: NDArray[np.float64]
    effective_mass: NDArray[np.float64]
    total_mass: NDArray[np.float64]
    mass: str
    requested: int = 0
    note: str = ""

    def normalized(self) -> NDArray[np.float64]:
        """(n, n_nodes, 3) shapes scaled so that the largest translation of each mode is 1 (its
        sign fixed by the largest component being positive)."""
        trans = np.abs(self.shapes[..., :2]).reshape(len(self.shapes), -1)
        k = np.argmax(trans, axis=1)
        peak = np.take_along_axis(self.shapes[..., :2].reshape(len(self.shapes), -1), k[:, None], axis=1)[:, 0]
        peak = np.where(peak == 0, 1.0, peak)
        return self.shapes / peak[:, None, None]

    def as_solution(self, normalized: bool = True):
        """The modes as a :class:`fem.Solution` whose load cases are the mode shapes (for VTK
        files and section forces of the modes)."""
        from .solve import Solution

        K, beams, springs = stiffness_matrix(self.model)
        u = self.normalized() if normalized else self.shapes
        n = len(u)
        G = cons.constraint_matrix(self.model.n_dof, [e for c in self.model.constraints for e in c.equations])
        return Solution(model=self.model, u=u, loads=np.zeros((self.model.n_dof, n)), beams=beams, springs=springs,
                        G=G, multipliers=np.zeros((n, G.shape[0])), condition=np.nan, residual=np.zeros(n))

    def write_vtk(self, out_dir: str | Path, stem: str = "modes", points_per_element: int = 12,
                  field_data: dict | None = None) -> list[Path]:
        """``<stem>_mode_NN.vtu`` per mode (normalized: the largest translation 1, so Warp By
        Vector's factor is the drawn amplitude in m) and ``<stem>.pvd`` playing them, its time the
        mode number; each file's field data gives ``field_data`` and the mode's frequency."""
        from .vtk import write_pvd, write_vtu

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        solution = self.as_solution()
        steps, written = [], []
        for k, f in enumerate(self.frequencies):
            name = f"{stem}_mode_{k + 1:02d}.vtu"
            written.append(write_vtu(out / name, solution, case=k, points_per_element=points_per_element,
                                     field_data={**(field_data or {}), "mode": k + 1, "frequency_Hz": float(f),
                                                 "effective_mass_y_z_rx": [float(v) for v in self.effective_mass[k]],
                                                 "normalization": "largest translation 1 (m); section forces of "
                                                                  "that shape"}))
            steps.append((k + 1, name))
        written.append(write_pvd(out / f"{stem}.pvd", steps, note="time = mode number (FieldData frequency_Hz)"))
        return written


def mass_matrix(model, lumped: bool = False, rotary_inertia: bool = False, beams=None):
    """The global mass matrix (n_dof, n_dof) of the beams' densities and the point masses
    (``beams``: the model's :class:`fem.assembly.BeamArrays`, if already assembled)."""
    from .mass import beam_masses

    if beams is None:
        _, beams, _ = stiffness_matrix(model)
    groups = []
    if len(beams.L):
        groups.append((beam_masses(model, beams, lumped, rotary_inertia), beams.dofs))
    if model.masses:
        nodes = np.array(sorted(model.masses), dtype=int)
        M = np.zeros((len(nodes), 3, 3))
        for k, n in enumerate(nodes):
            M[k] = model.node_mass(int(n))
        groups.append((M, element_dofs(nodes[:, None])))
    return assemble(model.n_dof, *groups)


def modal(model, n_modes: int = 6, mass: str = "consistent", rotary_inertia: bool = False,
          clip: bool = False) -> ModalSolution:
    """The lowest ``n_modes`` modes of ``model`` (see the module docstring).

    ``clip``: fewer modes where fewer DOFs carry mass or some inertia is beyond resolution
    (:data:`MODE_RESOLUTION`), instead of refusing; :attr:`ModalSolution.note` says why.

    Raises
    ------
    MechanismError
        The stiffness is singular (a mechanism: its frequency would be zero).
    ModelError
        No mass at all, or (without ``clip``) fewer finite modes than asked.
    """
    from .solve import hinge_nodes

    frame_model(model)
    n_modes = whole(n_modes, "n_modes", minimum=1)
    if mass not in ("consistent", "lumped"):
        raise ModelError(f"modal: mass must be 'consistent' or 'lumped', got {str(mass)[:40]!r}")
    K, beams, _ = stiffness_matrix(model)
    M = mass_matrix(model, mass == "lumped", rotary_inertia, beams)
    equations, owners = cons.model_equations(model, hinge_nodes(model), DOFS_PER_NODE)
    omega, U, asked, note = constrained_modes(model, K, M, equations, owners, n_modes, clip)
    n_modes = len(omega)
    coords = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
    r = np.zeros((model.n_dof, 3))
    r[0::3, 0] = 1.0
    r[1::3, 1] = 1.0
    r[0::3, 2], r[1::3, 2], r[2::3, 2] = -coords[:, 1], coords[:, 0], 1.0
    gamma = U.T @ (M @ r)                                   # (n_modes, 3)
    total = np.einsum("ik,ik->k", r, M @ r)
    return ModalSolution(model=model, frequencies=omega / (2 * np.pi), omega=omega,
                         shapes=U.T.reshape(n_modes, model.n_nodes, 3), effective_mass=gamma**2, total_mass=total,
                         mass=mass, requested=asked, note=note)


def constrained_modes(model, K, M, equations: list, owners: list[str], n_modes: int, clip: bool,
                      names: tuple[str, ...] = DOF_NAMES, balanced=None, no_mass: str | None = None):
    """The lowest modes of K phi = omega^2 M phi under the constraint equations, for the plane
    and the space solver alike: exact elimination (u = T u_M), the mechanism verdict
    (:func:`fem.solve.check_mechanism` with ``names`` and ``balanced``), the massless DOFs
    condensed statically (:func:`lowest_modes`), the modes beyond resolution refused or, with
    ``clip``, dropped and said in the note.

    Returns
    -------
    omega : (k,) ndarray            circular frequencies, rad/s
    U : (n_dof, k) ndarray          mass-normalized mode shapes
    asked : int                     the modes asked
    note : str                      why fewer than asked ("" if none)
    """
    from .solve import check_mechanism

    T, _, masters = cons.reduction(model.n_dof, equations, owners, names)
    Kr = (T.T @ K @ T).tocsc()
    Mr = (T.T @ M @ T).tocsc()
    check_mechanism(model, Kr, masters, T, names, balanced or balanced_stiffness_matrix)
    d = Mr.diagonal()
    if not np.any(d > 0):
        raise ModelError(no_mass or "modal: the model has no mass: give its sections a density (Section(rho=...)) "
                         "or add point masses (FrameModel.add_mass)")
    massed = int(np.count_nonzero(d > 0))
    asked = n_modes
    if n_modes > massed:
        if not clip:
            raise ModelError(f"modal: {n_modes} modes asked, but only {massed} DOFs carry mass")
        n_modes = massed
    mu, full_r = lowest_modes(Kr, Mr, n_modes)
    resolved = mu > MODE_RESOLUTION * mu[0]
    note = ""
    if not np.all(resolved) or n_modes < asked:
        kept = int(np.count_nonzero(resolved))
        parts = [f"only {massed} DOFs carry mass"] if n_modes < asked else []
        if n_modes > kept:
            parts.append(f"{n_modes - kept} mode(s) have an inertia below {MODE_RESOLUTION:g} of the lowest mode's "
                         "(or none): their frequencies are beyond what double precision resolves (practically "
                         "infinite; the modes given are those with that DOF statically condensed)")
        note = f"{kept} of the {asked} modes asked: " + "; ".join(parts)
        if not clip:
            raise ModelError(f"modal: {note}")
        mu, full_r = mu[resolved], full_r[:, resolved]
        n_modes = len(mu)
    lam = 1.0 / mu
    U = T @ full_r                                          # (n_dof, n_modes)
    norms = np.sqrt(np.einsum("ik,ik->k", U, M @ U))
    U = U / norms
    lam = np.maximum(lam, 0.0)
    return np.sqrt(lam), U, asked, note


def lowest_modes(Kr: sp.spmatrix, Mr: sp.spmatrix, n_modes: int) -> tuple[NDArray, NDArray]:
    """The ``n_modes`` largest mu = 1 / omega^2 of K_r phi = omega^2 M_r phi (descending, (k,))
    and their vectors (n, k), for K_r positive definite and M_r positive semi-definite.

    Dense (n <= DENSE_LIMIT): eigh of R^-T M_r R^-1, K_r = R^T R.  Sparse: eigsh in shift-invert
    mode at sigma = 0, which iterates with K_r^-1 M_r (one sparse LU of K_r) -- no dense matrix.
    """
    import scipy.linalg as sla

    n = Kr.shape[0]
    if n <= DENSE_LIMIT or n_modes >= n - 1:
        R = sla.cholesky(Kr.toarray(), lower=False)
        B = sla.solve_triangular(R, Mr.toarray(), trans="T")          # R^-T M
        A = sla.solve_triangular(R, B.T, trans="T").T                  # R^-T M R^-1
        mu, psi = sla.eigh(0.5 * (A + A.T), subset_by_index=[n - n_modes, n - 1])
        return mu[::-1], sla.solve_triangular(R, psi[:, ::-1])
    from .lazy import spla

    lam, phi = spla.eigsh((0.5 * (Kr + Kr.T)).tocsc(), k=n_modes, M=(0.5 * (Mr + Mr.T)).tocsc(), sigma=0.0,
                          which="LM")
    with np.errstate(divide="ignore"):
        mu = np.where(lam > 0, 1.0 / np.where(lam > 0, lam, 1.0), 0.0)
    order = np.argsort(-mu)
    return mu[order], phi[:, order]
