"""A spatial machine's dynamics (docs/dynamics.md, "Spatial machines"): its six lowest natural
frequencies in both models and the deflection of P under its own weight.

- The analytic model: the rigid platform (and the spindle on it) of 6x6 mass matrix M at P
  (:func:`analytic.spatial.inertia.rigid_body_mass`) on the Castigliano compliance C at P, the
  legs massless: K phi = omega^2 M phi, six modes, vectorized over poses.
- The FE model: the static comparison's frame with each rigid body a point mass (m, R J R^T) on
  a node at its centre rigidly linked to P, the bars' and cranks' densities on their sections
  (consistent mass) and the carriages' masses on the PUS slider nodes; massless DOFs condensed
  (:mod:`fem.space.modal`).  With massless legs it is the analytic model (to rounding); with
  leg masses it shows what the "massless legs" assumption costs.
"""
from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic.spatial.inertia import natural_modes, paired_modes, rigid_body_mass, weight_wrench
from compare.casefiles.axes import DEFLECTION_NAMES


def analytic_frequencies(analysis, masses) -> NDArray[np.float64]:
    """(n, 6) natural frequencies (Hz, ascending) of the rigid platform on the analytic model's
    compliance at each pose of ``analysis`` (a SpatialAnalysis)."""
    return analytic_modes(analysis, masses)[0]


def analytic_modes(analysis, masses):
    """The rigid platform's frequencies (n, 6) and shapes (n, 6, 6) at P, and its mass
    matrices (n, 6, 6), at each pose of ``analysis``."""
    M = rigid_body_mass(masses.bodies, analysis.config.rotation)
    return (*natural_modes(analysis.compliance, M), M)


def add_masses(case, frame, masses, config, index: int = 0) -> None:
    """Put ``masses`` (a SpatialMasses) on a spatial frame built for pose ``index`` (in place)."""
    from compare.models.machine import machine_of

    m, P = frame.model, frame.nodes["P"]
    R = np.asarray(config.rotation[index], dtype=float)
    origin = np.asarray(m.nodes[P], dtype=float)
    for label, body in (("platform", masses.platform), ("spindle", masses.spindle)):
        if body is None:
            continue
        node = P
        if np.any(body.at):
            node = m.add_node(*(origin + R @ body.at), name=f"{label} centre of mass")
            m.rigid_link(P, node, name=f"{label} on P")
        m.add_mass(node, body.m, R @ body.J @ R.T)
    if masses.carriage is not None:
        for node, _, factor in machine_of(case).carriage_nodes(frame):
            m.add_mass(node, masses.carriage * factor)   # held on its rail: only the rail's component moves
    for density, prefix in ((masses.bar_density, "bar_"), (masses.crank_density, "crank_")):
        if density is None:
            continue
        beams = [e for name, es in frame.groups.items() if name.startswith(prefix) for e in es]
        for k in sorted({int(m.beams[e][2]) for e in beams}):
            m.sections[k] = dataclasses.replace(m.sections[k], rho=density)


def fem_modes(case, config, masses, n_modes: int, index: int = 0):
    """The FE model's lowest ``n_modes`` modes at pose ``index`` (a SpaceModalSolution) and the
    frame they belong to."""
    from compare.models.machine import machine_of

    frame = machine_of(case).frame(config, index)
    add_masses(case, frame, masses, config, index)
    return frame.model.modal(n_modes, clip=True), frame


def self_weight(case, config, analytic_compliance: NDArray, masses, index: int = 0,
                frame=None) -> dict[str, Any]:
    """The deflection (dx, dy, dz, rx, ry, rz) of P under the machine's own weight at pose
    ``index`` of ``config``: FE with every mass given, analytic with the rigid bodies' weight as
    a wrench at P on ``analytic_compliance`` (6, 6) (its legs massless).  ``frame``: the pose's
    frame with the masses on it already (from :func:`fem_modes`)."""
    if frame is None:
        from compare.models.machine import machine_of

        frame = machine_of(case).frame(config, index)
        add_masses(case, frame, masses, config, index)
    m = frame.model
    load_case = m.add_gravity(masses.gravity, case=0)
    sol = m.solve(np.zeros((m.n_dof, 1)))
    d_fe = sol.displacement(frame.nodes["P"], load_case)
    W = weight_wrench(masses.bodies, config.rotation[index], masses.gravity)[0]
    d_an = np.asarray(analytic_compliance, dtype=float) @ W
    return {"fem": [float(v) for v in d_fe], "analytic": [float(v) for v in d_an],
            "wrench_of_the_platform_weight": [float(v) for v in W], "gravity": list(masses.gravity),
            "names": list(DEFLECTION_NAMES[6])}


def pose_modes(result, n_modes: int) -> dict[str, Any]:
    """JSON ``modes`` of a spatial pose report (the planar keys; vectors of six): both models'
    frequencies (Hz), their relative difference, the FE modes' effective masses (x, y, z in kg,
    rx, ry, rz in kg m^2 about the ground axes through the origin), the masses and the
    self-weight deflection."""
    case, masses = result.case, result.case.masses
    f_an, phi, M = analytic_modes(result.analytic, masses)
    an = f_an[0]
    modal, frame = fem_modes(case, result.analytic.config, masses, n_modes)
    fe = modal.frequencies
    best, mac = paired_modes(phi[0], modal.shapes[:, frame.nodes["P"]], M[0])
    k = min(len(an), len(fe))
    out = {"analytic": [float(v) for v in an], "fem": [float(v) for v in fe],
           "relative_difference": [float(abs(fe[i] - an[i]) / an[i]) for i in range(k)],
           "requested": int(n_modes), "fem_note": modal.note,
           "fem_effective_mass": [[float(v) for v in row] for row in modal.effective_mass],
           "masses": masses.describe(), "legs_massless": masses.legs_massless,
           "note": ("massless legs: the FE model has the analytic model's masses, so the two agree"
                    if masses.legs_massless else
                    "the FE model adds the bars', cranks' and carriages' masses the analytic model leaves out")}
    out["paired"] = {"fem_mode": [int(b) + 1 for b in best], "fem": [float(fe[b]) for b in best],
                     "mac": [float(v) for v in mac],
                     "relative_difference": [float((fe[b] - a) / a) for a, b in zip(an, best)],
                     "note": "per analytic mode the FE mode of the most similar motion of P (the mass-weighted MAC "
                             "on the platform's M); with leg masses the FE's other modes are the legs' own"}
    if modal.note:
        out["note"] += f"\nFE: {modal.note}"
    out["self_weight"] = self_weight(case, result.analytic.config, result.analytic.compliance[0], masses, frame=frame)
    return out


def write_mode_shapes(folder, result, n_modes: int, stem: str) -> list:
    """``<stem>_modes.pvd`` with ``<stem>_modes_mode_NN.vtu``: the FE frame's mode shapes
    (:mod:`fem.space.vtk`: ``displacement``, ``rotation``, the members curved by their end
    rotations), each scaled so that its largest translation is 1 (m; Warp By Vector's factor is
    the drawn amplitude), the section forces of that shape; time = the mode number."""
    from pathlib import Path

    from compare.outputs.vtk_fields import case_fields
    from fem.space.vtk import write_vtu
    from fem.vtk import write_pvd

    modal, frame = fem_modes(result.case, result.analytic.config, result.case.masses, n_modes)
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    shapes = modal.shapes / np.abs(modal.shapes[:, :, :3]).max(axis=(1, 2))[:, None, None]
    base = frame.model.solve(np.zeros((frame.model.n_dof, len(shapes))), check=False)
    solution = dataclasses.replace(base, u=shapes)   # the shapes as load cases (the loads zero)
    fields = case_fields(result.case)
    steps, written = [], []
    for k, f in enumerate(modal.frequencies):
        name = f"{stem}_modes_mode_{k + 1:02d}.vtu"
        extra = {"mode": k + 1, "frequency_Hz": float(f),
                 "effective_mass_x_y_z_rx_ry_rz": [float(v) for v in modal.effective_mass[k]],
                 "normalization": "largest translation 1 (m); section forces of that shape"}
        written.append(write_vtu(out / name, solution, case=k, field_data={**fields, **extra}))
        steps.append((k + 1, name))
    written.append(write_pvd(out / f"{stem}_modes.pvd", steps, note="time = mode number (FieldData frequency_Hz)"))
    return written


__all__ = ["add_masses", "analytic_frequencies", "fem_modes", "pose_modes", "self_weight", "write_mode_shapes"]
