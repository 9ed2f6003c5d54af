"""Natural frequencies and mode shapes of a frame model.

The generalized eigenproblem K_r phi = omega^2 M_r phi on the constrained system (K_r = T^T K T,
M_r = T^T M T, :mod:`fem.constraints`), so masses on the slave nodes of rigid links and joints
are kept.  DOFs without mass (a lumped matrix's rotations, a node with no beam mass) are
condensed statically -- exact for massless DOFs (K* = K_mm - K_m0 K_00^-1 K_0m).  The stiffness
is judged first (:mod:`fem.stability`): a mechanism is refused, naming its DOFs, as in a
static solve.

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
from .assembly import assemble, stiffness_matrix
from .checks import frame_model, whole
from .dofs import DOFS_PER_NODE, element_dofs
from .errors import ModelError
from .lazy import sp

DENSE_LIMIT = 3000
"""Massed DOFs up to which the eigenproblem is solved densely (scipy.linalg.eigh)."""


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
    """

    model: object
    frequencies: NDArray[np.float64]
    omega: NDArray[np.float64]
    shapes: NDArray[np.float64]
    effective_mass: NDArray[np.float64]
    total_mass: NDArray[np.float64]
    mass: str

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

    ``clip``: fewer modes where fewer DOFs carry mass, instead of refusing.

    Raises
    ------
    MechanismError
        The stiffness is singular (a mechanism: its frequency would be zero).
    ModelError
        No mass at all, or fewer massed DOFs than modes asked.
    """
    import scipy.linalg as sla

    from .solve import check_mechanism, hinge_nodes

    frame_model(model)
    n_modes = whole(n_modes, "n_modes", minimum=1)
    if mass not in ("consistent", "lumped"):
        raise ModelError(f"modal: mass must be 'consistent' or 'lumped', got {str(mass)[:40]!r}")
    K, beams, _ = stiffness_matrix(model)
    M = mass_matrix(model, mass == "lumped", rotary_inertia, beams)
    equations, owners = [], []
    for c in model.constraints:
        equations += c.equations
        owners += [c.name] * len(c.equations)
    for node in hinge_nodes(model):
        equations.append(cons.Equation(DOFS_PER_NODE * node + 2, (), 0.0))
        owners.append(f"hinge at {model.node_label(node)}")
    T, _, masters = cons.reduction(model.n_dof, equations, owners)
    Kr = (T.T @ K @ T).tocsc()
    Mr = (T.T @ M @ T).tocsc()
    check_mechanism(model, Kr, masters, T)
    d = Mr.diagonal()
    scale = float(np.max(np.abs(d))) if d.size else 0.0
    if not scale > 0:
        raise ModelError("modal: the model has no mass: give its sections a density (Section(rho=...)) or add point "
                         "masses (FrameModel.add_mass)")
    massed = np.flatnonzero(np.abs(d) > 1e-14 * scale)
    if clip:
        n_modes = min(n_modes, massed.size)
    if n_modes > massed.size:
        raise ModelError(f"modal: {n_modes} modes asked, but only {massed.size} DOFs carry mass")
    zero = np.setdiff1d(np.arange(Kr.shape[0]), massed)
    K_mm = Kr[massed][:, massed].toarray()
    M_mm = Mr[massed][:, massed].toarray()
    if zero.size:  # condense the massless DOFs
        from .lazy import spla

        K_00 = sp.csc_matrix(Kr[zero][:, zero])
        K_0m = Kr[zero][:, massed].toarray()
        lu = spla.splu(K_00)
        X = lu.solve(K_0m)
        K_mm = K_mm - K_0m.T @ X
    K_mm = 0.5 * (K_mm + K_mm.T)
    M_mm = 0.5 * (M_mm + M_mm.T)
    if massed.size <= DENSE_LIMIT:
        lam, phi = sla.eigh(K_mm, M_mm, subset_by_index=[0, n_modes - 1])
    else:
        from .lazy import spla

        lam, phi = spla.eigsh(sp.csc_matrix(K_mm), k=n_modes, M=sp.csc_matrix(M_mm), sigma=0.0, which="LM")
        order = np.argsort(lam)
        lam, phi = lam[order], phi[:, order]
    full_r = np.zeros((Kr.shape[0], n_modes))
    full_r[massed] = phi
    if zero.size:
        full_r[zero] = -X @ phi
    U = T @ full_r                                          # (n_dof, n_modes)
    norms = np.sqrt(np.einsum("ik,ik->k", U, M @ U))
    U = U / norms
    lam = np.maximum(lam, 0.0)
    omega = np.sqrt(lam)
    coords = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
    r = np.zeros((model.n_dof, 3))
    r[0::3, 0] = 1.0
    r[1::3, 1] = 1.0
    r[0::3, 2], r[1::3, 2], r[2::3, 2] = -coords[:, 1], coords[:, 0], 1.0
    gamma = U.T @ (M @ r)                                   # (n_modes, 3)
    total = np.einsum("ik,ik->k", r, M @ r)
    return ModalSolution(model=model, frequencies=omega / (2 * np.pi), omega=omega,
                         shapes=U.T.reshape(n_modes, model.n_nodes, 3), effective_mass=gamma**2, total_mass=total,
                         mass=mass)
