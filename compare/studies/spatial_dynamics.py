"""A spatial machine's dynamics (docs/dynamics.md, "Spatial machines"): its six lowest natural
frequencies in both models and the deflection of P under its own weight.

- The analytic model: the rigid platform (and the spindle on it) of 6x6 mass matrix M at P
  (:func:`analytic.spatial.inertia.rigid_body_mass`) on the Castigliano compliance C at P, the
  legs massless: K phi = omega^2 M phi, six modes, vectorized over poses.
- The FE model (the frame and its modal solve: :mod:`compare.studies.dynamics`): the static
  comparison's frame with each rigid body a point mass (m, R J R^T) on a node at its centre
  rigidly linked to P, the bars' and cranks' densities on their sections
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


def add_platform_bodies(model, P: int, masses, R: NDArray) -> None:
    """Put the platform's and spindle's rigid bodies of ``masses`` on node ``P`` of a space
    ``model`` at platform rotation ``R`` (3, 3), in place: a body centred at P on P, else on a node
    at its centre rigidly linked to P (inertia turned into ground axes, R J R^T)."""
    origin = np.asarray(model.nodes[P], dtype=float)
    for label, body in (("platform", masses.platform), ("spindle", masses.spindle)):
        if body is None:
            continue
        node = P
        if np.any(body.at):
            node = model.add_node(*(origin + R @ np.asarray(body.at, dtype=float)), name=f"{label} centre of mass")
            model.rigid_link(P, node, name=f"{label} on P")
        model.add_mass(node, body.m, R @ np.asarray(body.J, dtype=float) @ R.T)


def add_masses(case, frame, masses, config, index: int = 0) -> None:
    """Put ``masses`` (a SpatialMasses) on a spatial frame built for pose ``index`` (in place)."""
    from compare.models.machine import machine_of

    m = frame.model
    add_platform_bodies(m, frame.nodes["P"], masses, np.asarray(config.rotation[index], dtype=float))
    if masses.carriage is not None:
        for node, _, factor in machine_of(case).carriage_nodes(frame):
            m.add_mass(node, masses.carriage * factor)   # held on its rail: only the rail's component moves
    for density, prefix in ((masses.bar_density, "bar_"), (masses.crank_density, "crank_")):
        if density is None:
            continue
        beams = [e for name, es in frame.groups.items() if name.startswith(prefix) for e in es]
        for k in sorted({int(m.beams[e][2]) for e in beams}):
            m.sections[k] = dataclasses.replace(m.sections[k], rho=density)


def self_weight(config, analytic_compliance: NDArray, masses, d_fe: NDArray, index: int = 0) -> dict[str, Any]:
    """The self-weight deflection (dx, dy, dz, rx, ry, rz) of P at pose ``index`` of ``config``:
    the FE model's ``d_fe`` (every mass given) and the analytic model's, the rigid bodies' weight
    as a wrench at P on ``analytic_compliance`` (6, 6) (its legs massless)."""
    W = weight_wrench(masses.bodies, config.rotation[index], masses.gravity)[0]
    d_an = np.asarray(analytic_compliance, dtype=float) @ W
    return {"fem": [float(v) for v in d_fe], "analytic": [float(v) for v in d_an],
            "wrench_of_the_platform_weight": [float(v) for v in W], "gravity": list(masses.gravity),
            "names": list(DEFLECTION_NAMES[6])}


PAIR_MAC_MIN = 0.5  # a pair is an FE mode more like the analytic one than unlike it (MAC in [0, 1])


def paired_frequencies(analysis, masses, modal, frame) -> tuple[NDArray[np.float64], dict[str, Any]]:
    """The rigid platform's six frequencies at the first pose of ``analysis`` and, for the JSON
    ``modes.paired``, per analytic mode the FE mode (of ``modal`` on ``frame``) whose motion of
    P is most like it (mass-weighted MAC on the platform's M), its frequency and the difference."""
    f_an, phi, M = analytic_modes(analysis, masses)
    an, fe = f_an[0], modal.frequencies
    best, mac = paired_modes(phi[0], modal.shapes[:, frame.nodes["P"]], M[0])
    twin = mac >= PAIR_MAC_MIN  # else none of the FE modes asked moves P like it: no pair, not a number
    note = ("per analytic mode the FE mode of the most similar motion of P (the mass-weighted MAC on "
            "the platform's M); with leg masses the FE's other modes are the legs' own")
    if not twin.all():
        note += (f"; null where no FE mode of the {len(fe)} asked has a MAC of {PAIR_MAC_MIN} or more with it "
                 "(ask more with --modes)")
    return an, {"fem_mode": [int(b) + 1 if t else None for b, t in zip(best, twin)],
                "fem": [float(fe[b]) if t else None for b, t in zip(best, twin)],
                "mac": [float(v) for v in mac],
                "relative_difference": [float((fe[b] - a) / a) if t else None for a, b, t in zip(an, best, twin)],
                "note": note}


def write_mode_shapes(folder, modal, frame, stem: str, fields: dict) -> list:
    """``<stem>.pvd`` with ``<stem>_mode_NN.vtu``: the FE frame's mode shapes ``modal`` (a
    SpaceModalSolution of ``frame``'s model) through :mod:`fem.space.vtk` (``displacement``,
    ``rotation``, the members curved by their end rotations), each scaled so that its largest
    translation is 1 (m; Warp By Vector's factor is the drawn amplitude), the section forces of
    that shape; time = the mode number; ``fields`` the case's field data."""
    from pathlib import Path

    from fem.space.vtk import write_vtu
    from fem.vtk import write_pvd

    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    shapes = modal.shapes / np.abs(modal.shapes[:, :, :3]).max(axis=(1, 2))[:, None, None]
    base = frame.model.solve(np.zeros((frame.model.n_dof, len(shapes))), check=False)
    solution = dataclasses.replace(base, u=shapes)   # the shapes as load cases (the loads zero)
    steps, written = [], []
    for k, f in enumerate(modal.frequencies):
        name = f"{stem}_mode_{k + 1:02d}.vtu"
        extra = {"mode": k + 1, "frequency_Hz": float(f),
                 "effective_mass_x_y_z_rx_ry_rz": [float(v) for v in modal.effective_mass[k]],
                 "normalization": "largest translation 1 (m); section forces of that shape"}
        written.append(write_vtu(out / name, solution, case=k, field_data={**fields, **extra}))
        steps.append((k + 1, name))
    written.append(write_pvd(out / f"{stem}.pvd", steps, note="time = mode number (FieldData frequency_Hz)"))
    return written


__all__ = ["add_masses", "analytic_frequencies", "analytic_modes", "paired_frequencies", "self_weight",
           "write_mode_shapes"]
