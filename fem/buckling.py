"""Linearized buckling of a frame model: load factors and mode shapes, plane and space alike.

The forces of one load case's linear solve -- the members' axial forces N, the chord springs'
and the rigid links' forces -- give the geometric stiffness K_G (:mod:`fem.geometric`,
:mod:`fem.space.geometric`; :func:`geometric_stiffness`); the load factors lambda and the mode shapes
phi solve K_r phi = -lambda K_Gr phi on the constrained system (K_r = T^T K T, K_Gr = T^T K_G T,
:mod:`fem.constraints`): the loads times lambda make K + lambda K_G singular.  As the modes
(:mod:`fem.modal`), it is solved in its inverse form, -K_Gr phi = mu K_r phi with mu = 1 / lambda
(the lowest positive factors are the largest mu): symmetric as R^-T (-K_Gr) R^-1 (K_r = R^T R) on a
dense matrix up to :data:`fem.modal.DENSE_LIMIT` reduced DOFs, by Lanczos with K_r as the inner
product beyond (scipy's eigsh, one sparse LU of K_r).  The form is exact where K_G vanishes --
the axial DOFs, the rotations of bars, a frame whose compressed part is a few members -- those
DOFs have mu = 0 (no buckling at any load), and a mu below :data:`fem.modal.MODE_RESOLUTION` of
the largest is taken as 0.  The stiffness is judged first by the linear solve: a mechanism is
refused, naming its DOFs.

The factors come ascending, the positive ones first; where fewer positive ones exist than asked,
the negative ones follow (the loads reversed: -lambda times them buckles the frame), by ascending
|lambda|, and :attr:`BucklingSolution.note` says so.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from . import constraints as cons
from .errors import ModelError
from .lazy import sp

COMPRESSION_TOL = 1.0e-9
"""An axial force counts as compression below -COMPRESSION_TOL times the largest |N| of the case."""


@dataclass(frozen=True)
class BucklingSolution:
    """The lowest buckling load factors of one load case.

    Attributes
    ----------
    model : FrameModel or SpaceFrameModel
    load_case : int
    load_factors : (k,) ndarray        lambda: lambda times the case's loads buckles the frame
    shapes : (k, n_nodes, n) ndarray   mode shapes (n = 3 in the plane, 6 in space), K_r-normalized
    axial_forces : (m,) ndarray        the beams' axial forces N of the case (tension positive), N
    linear : Solution or SpaceSolution  the case's linear solve
    requested : int                    the modes asked
    note : str                         why fewer positive factors than asked ("" when none)
    """

    model: object
    load_case: int
    load_factors: NDArray[np.float64]
    shapes: NDArray[np.float64]
    axial_forces: NDArray[np.float64]
    linear: object
    requested: int
    note: str = ""

    def normalized(self) -> NDArray[np.float64]:
        """(k, n_nodes, n) shapes scaled so that the largest translation of each mode is 1 (its
        sign fixed by that component being positive)."""
        n_trans = 2 if self.shapes.shape[-1] == 3 else 3
        flat = self.shapes[..., :n_trans].reshape(len(self.shapes), -1)
        k = np.argmax(np.abs(flat), axis=1)
        peak = np.take_along_axis(flat, k[:, None], axis=1)[:, 0]
        return self.shapes / np.where(peak == 0, 1.0, peak)[:, None, None]

    def as_solution(self, normalized: bool = True):
        """The modes as a solution of the model's kind whose load cases are the mode shapes (for
        VTK files and the section forces of the shapes)."""
        u = self.normalized() if normalized else self.shapes
        n = len(u)
        lin = self.linear
        return replace(lin, u=u, loads=np.zeros((lin.loads.shape[0], n)), multipliers=np.zeros((n, lin.G.shape[0])),
                       condition=np.nan, residual=np.zeros(n), fixed_end=None, span=None)

    def write_vtk(self, out_dir: str | Path, stem: str = "buckling", points_per_element: int = 12,
                  field_data: dict | None = None) -> list[Path]:
        """``<stem>_mode_NN.vtu`` per mode (normalized: the largest translation 1 m) and
        ``<stem>.pvd`` playing them, its time the mode number; each file's field data gives
        ``field_data``, the load case and the mode's load factor."""
        from .vtk import write_pvd, write_vtu

        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        solution = self.as_solution()
        write = getattr(solution, "write_vtu", None) or (
            lambda path, case, ppe, fields: write_vtu(path, solution, case, ppe, fields))
        steps, written = [], []
        for k, factor in enumerate(self.load_factors):
            name = f"{stem}_mode_{k + 1:02d}.vtu"
            written.append(write(out / name, k, points_per_element,
                                 {**(field_data or {}), "mode": k + 1, "load_case": self.load_case,
                                  "load_factor": float(factor),
                                  "normalization": "largest translation 1 (m); section forces of that shape"}))
            steps.append((k + 1, name))
        written.append(write_pvd(out / f"{stem}.pvd", steps, note="time = mode number (FieldData load_factor)"))
        return written


def check_compression(N: NDArray, N_springs: NDArray, case: int) -> None:
    """A ModelError naming load case ``case`` when no beam and no spring (nor rigid link: their
    axial forces with the springs', tension positive) is in compression."""
    forces = np.concatenate([np.ravel(N), np.ravel(N_springs)])
    scale = float(np.max(np.abs(forces))) if forces.size else 0.0
    if not (scale > 0 and np.any(forces < -COMPRESSION_TOL * scale)):
        span = f"axial forces from {forces.min():.4g} to {forces.max():.4g} N" if forces.size else "no members"
        raise ModelError(f"buckling: load case {case} puts no member in compression ({span}): nothing buckles "
                         "under it; pick a load case that compresses a member")


def buckle(model, K: sp.spmatrix, K_G: sp.spmatrix, equations: list, owners: list[str], n_modes: int,
           names: tuple[str, ...], case: int) -> tuple[NDArray, NDArray, str]:
    """The ``n_modes`` lowest load factors of K phi = -lambda K_G phi under the constraint
    equations (the module docstring), for the plane and the space solver alike (the stiffness
    already judged by the case's linear solve).

    Returns
    -------
    load_factors : (k,) ndarray    ascending, the positive first
    U : (n_dof, k) ndarray         mode shapes, phi^T K phi = 1
    note : str                     why fewer positive factors than asked ("" when none)
    """
    from .modal import MODE_RESOLUTION

    T, _, _ = cons.reduction(model.n_dof, equations, owners, names)
    Kr = (T.T @ K @ T).tocsc()
    Gr = (-(T.T @ K_G @ T)).tocsc()
    mu, phi = _eigen(Kr, Gr, n_modes)
    big = float(np.max(np.abs(mu))) if mu.size else 0.0
    live = np.abs(mu) > MODE_RESOLUTION * big
    positive = np.flatnonzero(live & (mu > 0))
    positive = positive[np.argsort(-mu[positive])]
    if positive.size == 0:
        raise ModelError(f"buckling: load case {case} compresses no free DOF (the compressed members are held "
                         "transversely by the supports): nothing buckles under it")
    negative = np.flatnonzero(live & (mu < 0))
    negative = negative[np.argsort(mu[negative])]
    order = np.concatenate([positive, negative])[:n_modes]
    note = ""
    if len(positive) < n_modes:
        note = (f"{len(positive)} positive load factor(s) of the {n_modes} asked"
                + (f"; then {len(order) - len(positive)} negative one(s): the loads reversed" if len(order) > len(positive)
                   else "") + (f"; {n_modes - len(order)} more do not exist (no geometric stiffness left)"
                               if len(order) < n_modes else ""))
    return 1.0 / mu[order], T @ phi[:, order], note


def _eigen(Kr: sp.csc_matrix, Gr: sp.csc_matrix, n_modes: int) -> tuple[NDArray, NDArray]:
    """mu and vectors (n, k) of Gr phi = mu Kr phi: all of them densely (n <= DENSE_LIMIT), else
    the ``n_modes`` largest and, where fewer are positive, the ``n_modes`` smallest."""
    import scipy.linalg as sla

    from .modal import DENSE_LIMIT

    n = Kr.shape[0]
    if n <= DENSE_LIMIT or n_modes >= n - 1:
        R = sla.cholesky(Kr.toarray(), lower=False)
        B = sla.solve_triangular(R, Gr.toarray(), trans="T")
        A = sla.solve_triangular(R, B.T, trans="T").T
        mu, psi = sla.eigh(0.5 * (A + A.T))
        return mu, sla.solve_triangular(R, psi)
    from .lazy import spla

    M, A = (0.5 * (Kr + Kr.T)).tocsc(), (0.5 * (Gr + Gr.T)).tocsc()
    mu, phi = spla.eigsh(A, k=n_modes, M=M, which="LA")
    if np.count_nonzero(mu > 0) < n_modes:
        low, vec = spla.eigsh(A, k=n_modes, M=M, which="SA")
        mu, phi = np.concatenate([mu, low]), np.concatenate([phi, vec], axis=1)
    return mu, phi


def geometric_stiffness(model, solution, case: int, dim, rigid_links: bool = True) -> tuple[sp.spmatrix, NDArray]:
    """The global geometric stiffness (n_dof, n_dof) of ``model`` under the forces of load case
    ``case`` of ``solution``: the beams' and chord springs' K_G of their axial forces
    (``dim.geometric_matrix``) plus, with ``rigid_links`` (the default), the rigid links' from
    their link forces (:func:`fem.geometric.rigid_link_geometric`); and the beams' local K_G
    (m, p, p)."""
    from .geometric import rigid_link_geometric

    K_G, local = dim.geometric_matrix(model, solution.beams, *dim.axial_forces(solution, case))
    if rigid_links:
        K_G = K_G + rigid_link_geometric(model, solution, case)
    return K_G, local


def buckling(model, n_modes: int, load_case: int, dim, extra_geometric=None,
             rigid_links: bool = True) -> BucklingSolution:
    """Linearized buckling of ``model`` under load case ``load_case`` (the module docstring),
    for the plane and the space solver alike (``dim``: its :class:`fem.dimension.Dimension`).
    K_G is :func:`geometric_stiffness`'s: the members', the chord springs' and (``rigid_links``
    True, the default) the rigid links'; ``rigid_links=False`` leaves the links' out (the
    solver's factors before it had them: a compressed rigid lever then buckles nothing).
    ``extra_geometric`` (optional): a function of the linear solution giving an (n_dof, n_dof)
    geometric stiffness added to it (a caller's term the solver has not).

    Raises
    ------
    MechanismError
        The model is a mechanism (as its static solve).
    ModelError
        The load case does not exist, or compresses nothing that can buckle.
    """
    from .checks import whole

    dim.check(model)
    n_modes = whole(n_modes, "n_modes", minimum=1)
    case = check_case(load_case, model.n_cases())
    linear = dim.solve(model, None, True)
    N, N_links = dim.axial_forces(linear, case)
    others = N_links[[k for k, *_ in dim.chords(model)]]
    if rigid_links:
        from .geometric import rigid_link_axial_forces

        others = np.concatenate([others, rigid_link_axial_forces(model, linear, case)])
    check_compression(N, others, case)
    K_G, _ = geometric_stiffness(model, linear, case, dim, rigid_links)
    if extra_geometric is not None:
        K_G = K_G + extra_geometric(linear)
    K, _, _ = dim.stiffness(model)
    equations, owners = dim.equations(model, linear)
    factors, U, note = buckle(model, K, K_G, equations, owners, n_modes, dim.names, case)
    return BucklingSolution(model=model, load_case=case, load_factors=factors,
                            shapes=U.T.reshape(len(factors), model.n_nodes, len(dim.names)), axial_forces=N,
                            linear=linear, requested=n_modes, note=note)


def check_case(load_case, n_cases: int) -> int:
    """``load_case`` as an int in [0, n_cases), or a ModelError naming it."""
    from .checks import whole

    case = whole(load_case, "buckling: load_case")
    if case >= n_cases:
        raise ModelError(f"buckling: load case {case} does not exist (the model has {n_cases}, numbered from 0)")
    return case
