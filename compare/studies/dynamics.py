"""The machine's dynamics (docs/dynamics.md): the lowest natural
frequencies of both models, and the deflection under the machine's own weight.

- The analytic model, in the tool's spirit: the rigid platform (and the spindle on it) on the
  Castigliano stiffness K at P, the legs massless: omega^2 the eigenvalues of M_p^-1 K (three
  modes), M_p the rigid body's mass matrix at P.
- The FE model: the same frame as the static comparison, with the platform and spindle masses
  (the spindle on a node rigidly linked to P), the bars' and cranks' densities (consistent
  mass) and the carriages' masses at the sliders; massless DOFs condensed (:mod:`fem.modal`).
  With massless bars and carriages it equals the analytic model; with them it shows what the
  "massless legs" assumption costs.
"""
from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
from numpy.typing import NDArray
from compare.casefiles.masses import Masses
from compare.models.machine import machine_of
from compare.models.mass import weight_displacement


def rigid_body_mass(masses: Masses, phi: float) -> NDArray[np.float64]:
    """(3, 3) mass matrix of the platform and the spindle at P, (y, z, phi), at platform angle
    ``phi``: a mass m at r from P adds [[m, 0, -m r_z], [0, m, m r_y], [-m r_z, m r_y, J + m |r|^2]]
    (r turned by phi into the world frame)."""
    M = np.zeros((3, 3))
    if masses.platform is not None:
        M += np.diag([masses.platform[0], masses.platform[0], masses.platform[1]])
    if masses.spindle is not None:
        m, J, (ry, rz) = masses.spindle
        c, s = np.cos(phi), np.sin(phi)
        y, z = c * ry - s * rz, s * ry + c * rz
        M += np.array([[m, 0.0, -m * z], [0.0, m, m * y], [-m * z, m * y, J + m * (y * y + z * z)]])
    return M


def analytic_frequencies(K: NDArray, masses: Masses, phi: NDArray) -> NDArray[np.float64]:
    """(n, 3) natural frequencies (Hz, ascending) of the rigid platform on K (n, 3, 3), in the
    inverse form that stays exact as an inertia goes to zero: mu = 1 / omega^2 the eigenvalues
    of L^T K^-1 L (L L^T = M_p, Cholesky), the lowest modes the largest mu.  A mode whose mu is
    below fem.modal.MODE_RESOLUTION of the largest (a platform J ~1e-16 of m |r|^2) has no
    digits left: NaN (its frequency practically infinite, the other two those with the rotation
    condensed), where eig(M_p^-1 K) gave 0 Hz and a wrong second mode.  A point platform, K
    (n, 2, 2): (n, 2), the point mass m at P on K, f = sqrt(eig(K) / m) / (2 pi)."""
    from fem.modal import MODE_RESOLUTION

    K = np.asarray(K, dtype=float)
    n_dof = K.shape[-1]
    phi = np.broadcast_to(np.asarray(phi, dtype=float), (len(K),))
    out = np.empty((len(K), n_dof))
    for value in np.unique(phi):
        rows = np.flatnonzero(phi == value)
        M = rigid_body_mass(masses, float(value))[:n_dof, :n_dof]
        try:
            Lc = np.linalg.cholesky(M)
        except np.linalg.LinAlgError:
            raise ValueError("masses: the platform's mass matrix is not positive definite: give the platform (or "
                             "the spindle) a mass and a rotational inertia J > 0") from None
        S = np.swapaxes(Lc, 0, 1) @ np.linalg.inv(K[rows]) @ Lc
        mu = np.linalg.eigvalsh(0.5 * (S + np.swapaxes(S, 1, 2)))[:, ::-1]     # descending
        resolved = mu > MODE_RESOLUTION * mu[:, :1]
        with np.errstate(divide="ignore"):
            out[rows] = np.where(resolved, 1.0 / np.sqrt(np.where(resolved, mu, 1.0)), np.nan) / (2 * np.pi)
    return out


def add_masses(case, frame, masses: Masses, config, index: int = 0) -> None:
    """Put ``masses`` on a frame built for ``case`` at pose ``index`` of ``config`` (in place)."""
    if case.spatial:
        from compare.studies import spatial_dynamics

        return spatial_dynamics.add_masses(case, frame, masses, config, index)
    m = frame.model
    P = frame.nodes["P"]
    if masses.platform is not None:
        m.add_mass(P, *masses.platform)
    if masses.spindle is not None:
        mass, J, (ry, rz) = masses.spindle
        phi = float(config.poses[index, 2])
        c, s = np.cos(phi), np.sin(phi)
        y0, z0 = m.nodes[P]
        node = m.add_node(y0 + c * ry - s * rz, z0 + s * ry + c * rz, name="spindle")
        m.rigid_link(P, node, name="spindle on the platform")
        m.add_mass(node, mass, J)
    if masses.carriage is not None:
        for node, direction, factor in machine_of(case).carriage_nodes(frame):
            m.add_mass(node, masses.carriage * factor, 0.0, direction)
    table = np.asarray(m.beams, dtype=float).reshape(-1, 6)
    for density, groups in ((masses.bar_density, ("bar_",)), (masses.crank_density, ("crank_",))):
        if density is None:
            continue
        beams = [e for name, es in _beam_groups(frame).items() if name.startswith(groups) for e in es]
        for k in sorted({int(table[e, 2]) for e in beams}):
            m.sections[k] = dataclasses.replace(m.sections[k], rho=density)


def _beam_groups(frame) -> dict[str, list[int]]:
    groups = getattr(frame, "groups", None)
    if groups:
        return groups
    return {name: list(map(int, elements)) for name, elements in frame.bar_elements.items()}


def fem_modes(case, config, masses: Masses, n_modes: int, index: int = 0):
    """The FE model's lowest ``n_modes`` modes at pose ``index`` of ``config`` (fem.ModalSolution)
    and the frame they belong to."""
    frame = machine_of(case).frame(config, index)
    add_masses(case, frame, masses, config, index)
    return frame.model.modal(n_modes, clip=True), frame


def self_weight(case, config, analytic_compliance: NDArray, masses: Masses, index: int = 0,
                frame=None) -> dict[str, Any]:
    """The deflection of P under the machine's own weight: the FE model with every mass given
    (bars, cranks, carriages, platform, spindle), and the analytic model with the platform's and
    spindle's weight as a wrench at P (its legs are massless).  ``frame``: the frame of that
    pose with the masses on it already (:func:`fem_modes`'), else built here; a gravity load
    case is added to it."""
    if frame is None:
        frame = machine_of(case).frame(config, index)
        add_masses(case, frame, masses, config, index)
    n_dof = np.shape(analytic_compliance)[-1]  # 2: a point platform, (dy, dz)
    d_fe = weight_displacement(frame, masses.gravity)[:n_dof]
    if case.spatial:
        from compare.studies import spatial_dynamics

        return spatial_dynamics.self_weight(config, analytic_compliance, masses, d_fe, index)
    g = np.asarray(masses.gravity, dtype=float)
    W = np.zeros(3)
    if masses.platform is not None:
        W[:2] += masses.platform[0] * g
    if masses.spindle is not None:
        mass, _, (ry, rz) = masses.spindle
        phi = float(config.poses[index, 2])
        r = np.array([np.cos(phi) * ry - np.sin(phi) * rz, np.sin(phi) * ry + np.cos(phi) * rz])
        W[:2] += mass * g
        W[2] += r[0] * mass * g[1] - r[1] * mass * g[0]
    W = W[:n_dof]
    d_an = np.asarray(analytic_compliance, dtype=float) @ W
    return {"fem": [float(v) for v in d_fe], "analytic": [float(v) for v in d_an],
            "wrench_of_the_platform_weight": [float(v) for v in W], "gravity": list(masses.gravity)}


def pose_modes(result, n_modes: int) -> dict[str, Any]:
    """JSON ``modes`` of a pose report: both models' lowest frequencies (Hz), their relative
    difference over the analytic model's three, the effective masses of the FE modes, the
    masses used and the self-weight deflection."""
    case = result.case
    masses = case.masses
    config = result.analytic.config
    paired = None
    if not case.spatial:
        an = analytic_frequencies(result.analytic.stiffness[:1], masses, config.poses[:1, 2])[0]
    modal, frame = fem_modes(case, config, masses, n_modes)
    if case.spatial:  # the rigid platform's six modes, each beside the FE mode most like it
        from compare.studies import spatial_dynamics

        an, paired = spatial_dynamics.paired_frequencies(result.analytic, masses, modal, frame)
    fe = modal.frequencies
    k = min(len(an), len(fe))
    out = {"analytic": [float(v) if np.isfinite(v) else None for v in an], "fem": [float(v) for v in fe],
           "relative_difference": [float(abs(fe[i] - an[i]) / an[i]) if np.isfinite(an[i]) else None
                                   for i in range(k)],
           "requested": int(n_modes), "fem_note": modal.note,
           "fem_effective_mass": [[float(v) for v in row] for row in modal.effective_mass],
           "masses": masses.describe(), "legs_massless": masses.legs_massless,
           "note": ("massless legs: the FE model has the analytic model's masses, so the two agree"
                    if masses.legs_massless else
                    "the FE model adds the bars', cranks' and carriages' masses the analytic model leaves out")}
    missing = [] if all(v is not None for v in out["analytic"]) else \
        ["analytic: a mode of an inertia below 1e-12 of the others' is beyond resolution (blank)"]
    if modal.note:
        missing.insert(0, f"FE: {modal.note}")
    if missing:
        out["note"] += "\n" + "\n".join(missing)
    if paired is not None:
        out["paired"] = paired
    out["self_weight"] = self_weight(case, config, result.analytic.compliance[0], masses, frame=frame)
    return out


def write_mode_shapes(folder, result, n_modes: int, stem: str) -> list:
    """``<stem>_modes.pvd`` with ``<stem>_modes_mode_NN.vtu``: the FE model's mode shapes."""
    from compare.outputs.vtk_fields import case_fields

    modal, frame = fem_modes(result.case, result.analytic.config, result.case.masses, n_modes)
    if result.case.spatial:
        from compare.studies import spatial_dynamics

        return spatial_dynamics.write_mode_shapes(folder, modal, frame, f"{stem}_modes", case_fields(result.case))
    return modal.write_vtk(folder, f"{stem}_modes", field_data=case_fields(result.case))


def sweep_lowest(sweep, progress=None) -> dict[str, Any]:
    """Per point the lowest frequency of both models (Hz, None where invalid): the analytic one
    from the batched K, the FE one from a modal solve per valid point."""
    case = sweep.case
    masses = case.masses
    if case.spatial:
        from compare.studies import spatial_dynamics

        an = spatial_dynamics.analytic_frequencies(sweep.analytic, masses)[:, 0]
    else:
        an = analytic_frequencies(sweep.analytic.stiffness, masses, sweep.analytic.config.poses[:, 2])[:, 0]
    fe = np.empty(len(an))
    for i in range(len(an)):
        modal, _ = fem_modes(case, sweep.analytic.config, masses, 1, i)
        fe[i] = modal.frequencies[0]
        if progress is not None:
            progress(1)
    full_an, full_fe = sweep.full(an), sweep.full(fe)
    def listed(v):
        return [None if not np.isfinite(x) else float(x) for x in v]
    rel = np.abs(fe - an) / an if len(an) else np.zeros(0)
    return {"analytic": listed(full_an), "fem": listed(full_fe), "masses": masses.describe(),
            "legs_massless": masses.legs_massless,
            "lowest": {"analytic": float(np.min(an)) if len(an) else None, "fem": float(np.min(fe)) if len(fe) else None},
            "max_relative_difference": float(np.max(rel)) if len(rel) else None}


def with_mode_columns(csv_text: str, modes: dict | None) -> str:
    """The points CSV with ``f1_analytic_Hz`` and ``f1_fem_Hz`` appended (the lowest frequency
    per point), or unchanged without modes."""
    if not modes:
        return csv_text
    from compare.outputs.table import csv_number

    lines = csv_text.rstrip("\n").split("\n")
    out = [lines[0] + ",f1_analytic_Hz,f1_fem_Hz"]
    for line, a, f in zip(lines[1:], modes["analytic"], modes["fem"]):
        out.append(f"{line},{csv_number(a)},{csv_number(f)}")
    return "\n".join(out) + "\n"


def mode_lines(modes: dict) -> list[str]:
    """Text lines of a sweep's lowest frequencies."""
    low = modes["lowest"]
    rel = modes["max_relative_difference"]
    return [f"lowest natural frequency over the valid points: analytic {low['analytic']:.6g} Hz, FE {low['fem']:.6g} Hz "
            f"(per point FE vs analytic to {rel:.2e}; "
            + ("massless legs)" if modes["legs_massless"] else "the FE model adds the legs' masses)")]


def _map_axes(study):
    """A map's two drawn axes as (values, label) each -- y, z of a planar map; a spatial map's
    ``grid_names`` (m, or deg for an angle) --, the index of the drawn slice (a 3D grid: its
    middle z-level) and the grid's shape."""
    from compare.outputs.figures import axis_shown

    names = study.grid_names
    shape = tuple(len(a) for a in study.grid)
    level = (slice(None), slice(None)) + ((len(study.grid[2]) // 2,) if len(shape) == 3 else ())
    return axis_shown(names[0], study.grid[0]), axis_shown(names[1], study.grid[1]), level, shape


def figure_modes(sweep, modes: dict):
    """The lowest natural frequency per point, both models: two maps of a workspace, or two
    curves along a trajectory."""
    from compare.outputs.figures import pyplot

    plt = pyplot()
    case, study = sweep.case, sweep.case.study
    an = np.array([np.nan if v is None else v for v in modes["analytic"]], dtype=float)
    fe = np.array([np.nan if v is None else v for v in modes["fem"]], dtype=float)
    m = modes["masses"]
    parts = [f"platform {m['platform']['m']:g} kg" if m["platform"] else "",
             f"spindle {m['spindle']['m']:g} kg" if m["spindle"] else "",
             f"carriages {m['carriages']:g} kg" if m["carriages"] else "",
             f"bars {m['bar_density']:g} kg/m^3" if m["bar_density"] else "",
             f"cranks {m['crank_density']:g} kg/m^3" if m["crank_density"] else ""]
    title = (f"{case.name}\nlowest natural frequency (Hz); masses: {', '.join(p for p in parts if p)}\n"
             "analytic: the rigid platform on its K, massless legs; FE: every mass given")
    if study.kind == "workspace":
        (y, ly), (z, lz), level, shape = _map_axes(study)
        fig, axes = plt.subplots(1, 2, figsize=(12, 5.5), dpi=110, layout="constrained")
        for ax, values, label in zip(axes, (an, fe), ("analytic", "FE")):
            mesh = ax.pcolormesh(y, z, values.reshape(shape)[level].T, shading="nearest", cmap="viridis")
            fig.colorbar(mesh, ax=ax, label="f1 (Hz)", shrink=0.8)
            ax.set_title(label + " (its own colour scale)" + (f" at z = {study.grid[2][level[2]]:g} m"
                                                             if len(shape) == 3 else ""), fontsize=10)
            ax.set_xlabel(ly)
            ax.set_ylabel(lz)
            if ly.endswith("(m)") and lz.endswith("(m)"):
                ax.set_aspect("equal")
    else:
        fig, ax = plt.subplots(figsize=(8, 4.5), dpi=110, layout="constrained")
        ax.plot(study.parameter, an, "-", color="tab:blue", lw=2, label="analytic")
        ax.plot(study.parameter, fe, "o", color="tab:orange", mfc="none", ms=4, label="FE")
        ax.set_xlabel(study.parameter_label)
        ax.set_ylabel("f1 (Hz)")
        ax.grid(alpha=0.3)
        ax.legend()
    fig.suptitle(title, fontsize=9)
    return fig
