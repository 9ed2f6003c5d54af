"""A lower-mobility machine's natural modes (docs/lower-mobility.md, "Natural frequencies"): the
rigid platform on the machine's stiffness at P in both models, the legs massless (the case's
``masses`` block: :func:`compare.casefiles.lower_block.parse_lower_masses`).

- The analytic model: the platform's 6x6 mass matrix M at P
  (:func:`analytic.spatial.inertia.rigid_body_mass`) on the leg-chain compliance C at P
  (:func:`analytic.spatial.lower.reduce_machine`).  Where the machine carries k wrenches rigidly
  (rigid parts: C is 0 along them, ``LowerAnalysis.rigid``) the platform moves only in the
  r = 6 - k twists T those wrenches do no work on, and its modes are those of the constrained
  system

      K_T s = omega^2 (T^T M T) s,   K_T^-1 = U^T D^-1 C D^-1 U,   T = D U,

  U (6, r) an orthonormal basis of the complement of the scaled rigid wrenches D W_r
  (D = diag(1, 1, 1, L, L, L), L the machine's size), solved in the inverse form of
  :func:`analytic.spatial.inertia.natural_modes`; the k rigid directions have no frequency and
  are reported as rigid (null in the JSON, "rigid" in the text), never as a number.
- The FE model: the static comparison's frame (:func:`compare.models.lower_frame.build_lower_frame`,
  its loops of rigid parts closed exactly) with each rigid body a point mass (m, R J R^T) on a
  node at its centre rigidly linked to P (as :func:`compare.studies.spatial_dynamics.add_masses`);
  :func:`fem.space.modal.modal` reduces K and M with the same constraint matrix (u = T u_M, the
  loop MPCs included), so a rigid direction carries no mass there either and the FE gives r
  modes.  With massless legs both models are the same system: FE = analytic to rounding.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from analytic.spatial.inertia import natural_modes, paired_modes, rigid_body_mass
from analytic.spatial.kinematics import rotation_matrices
from compare.casefiles.errors import CaseError
from compare.models.lower import LowerAnalysis, LowerMobilityModel

NO_MASSES = "--modes: the case has no masses block (masses: {platform: {m, J}, ...}; docs/lower-mobility.md)"
RIGID_NOTE = ("the machine carries {k} wrench(es) rigidly (rigid parts): its platform moves in {r} twists only, and "
              "the modes are those of that constrained system; the {k} rigid direction(s) have no frequency (rigid)")


def require_masses(case) -> None:
    """Refuse ``--modes`` on a case without a ``masses`` block (CaseError naming ``masses``)."""
    if case.masses is None:
        raise CaseError(NO_MASSES, "masses")


def free_twists(rigid: NDArray, length: float) -> NDArray[np.float64]:
    """(n, 6, r) the twists the rigid wrenches ``rigid`` (n, 6, k) do no work on, T = D U with U
    orthonormal (D = diag(1, 1, 1, L, L, L), L = ``length`` m): W_r^T T = 0, r = 6 - k."""
    rigid = np.asarray(rigid, dtype=float)
    n, k = rigid.shape[0], rigid.shape[2]
    D = np.array([1.0] * 3 + [float(length)] * 3)
    if k == 0:
        return np.broadcast_to(np.diag(D), (n, 6, 6)).copy()
    U = np.linalg.svd(D[None, :, None] * rigid, full_matrices=True)[0]   # D W_r: its complement
    return D[None, :, None] * U[:, :, k:]


def analytic_modes(analysis: LowerAnalysis, masses, length: float):
    """The constrained rigid platform's modes at every pose of ``analysis`` (module docstring).

    Returns
    -------
    frequencies : (n, 6)  Hz, ascending; the last k NaN (the rigid directions)
    shapes : (n, 6, r)    twists of P (dx .. rz), column j mode j, phi^T M phi = 1
    M : (n, 6, 6)         the platform's mass matrix at P (kg, kg m, kg m^2)
    k : int               the rigid directions
    """
    R = rotation_matrices(analysis.poses[:, 3:])
    M = rigid_body_mass(masses.bodies, R)
    T = free_twists(analysis.rigid, length)
    D = np.array([1.0] * 3 + [float(length)] * 3)
    U = T / D[None, :, None]
    CT = np.swapaxes(U, 1, 2) @ (analysis.compliance / D[None, :, None] / D[None, None, :]) @ U
    MT = np.swapaxes(T, 1, 2) @ M @ T
    f, s = natural_modes(CT, 0.5 * (MT + np.swapaxes(MT, 1, 2)))
    k = 6 - T.shape[2]
    out = np.concatenate([f, np.full((len(f), k), np.nan)], axis=1)
    return out, T @ s, M, k


def add_masses(frame, masses, R: NDArray) -> None:
    """Put the rigid bodies of ``masses`` on ``frame`` (a LowerFrame) at platform rotation ``R``
    (3, 3), in place: a body centred at P on P, else on a node at its centre rigidly linked to P."""
    from compare.studies.spatial_dynamics import add_platform_bodies

    add_platform_bodies(frame.model, frame.nodes["P"], masses, R)


def fem_modes(case, analysis: LowerAnalysis, n_modes: int, index: int = 0):
    """The FE model's lowest ``n_modes`` modes at pose ``index`` of ``analysis`` (a
    SpaceModalSolution, fewer where the machine has rigid directions: its note says so) and the
    LowerFrame they belong to."""
    frame = LowerMobilityModel(case).frame(analysis.config, index)
    add_masses(frame, case.masses, rotation_matrices(analysis.poses[index:index + 1, 3:])[0])
    return frame.model.modal(n_modes, clip=True), frame


def _listed(values) -> list:
    return [float(v) if np.isfinite(v) else None for v in values]


def pose_modes(result, n_modes: int) -> dict[str, Any]:
    """JSON ``modes`` of a lower-mobility pose report (``result`` a LowerResult): the keys of the
    full-mobility report (:func:`compare.studies.dynamics.pose_modes`) -- ``analytic``, ``fem``
    (Hz), ``relative_difference``, ``requested``, ``fem_note``, ``fem_effective_mass``,
    ``masses``, ``legs_massless``, ``note``, ``paired`` -- and ``rigid_directions`` (k: the
    analytic entries past the 6 - k free ones are null, rigid) with ``rigid_wrenches`` (k, 6).
    Both models list the lowest ``n_modes`` (at most 6 analytic: the platform's), and ``paired``
    pairs only those analytic modes (a mode above the FE's N has no FE twin to be paired with)."""
    case = result.case
    require_masses(case)
    length = LowerMobilityModel(case).length_scale
    f, phi, M, k = analytic_modes(result.analytic, case.masses, length)
    shown = min(int(n_modes), 6)  # the lowest N asked, as the FE's: no analytic mode without its FE twin
    an = f[0][:shown]
    modal, frame = fem_modes(case, result.analytic, n_modes)
    fe = modal.frequencies
    n = min(len(an), len(fe))
    out = {"analytic": _listed(an), "fem": [float(v) for v in fe],
           "relative_difference": [float(abs(fe[i] - an[i]) / an[i]) if np.isfinite(an[i]) else None
                                   for i in range(n)],
           "requested": int(n_modes), "fem_note": modal.note,
           "fem_effective_mass": [[float(v) for v in row] for row in modal.effective_mass],
           "masses": case.masses.describe(), "legs_massless": True,
           "rigid_directions": k, "rigid_wrenches": np.asarray(result.analytic.rigid[0]).T.tolist(),
           "note": "massless legs in both models: the FE model has the analytic model's masses, so the two agree"}
    if k:
        out["note"] += "\n" + RIGID_NOTE.format(k=k, r=6 - k)
    elif modal.note:
        out["note"] += f"\nFE: {modal.note}"
    r = min(6 - k, shown)  # the free modes shown, each paired with one of the FE's
    best, mac = paired_modes(phi[0][:, :r], modal.shapes[:, frame.nodes["P"]], M[0])
    out["paired"] = {"fem_mode": [int(b) + 1 for b in best], "fem": [float(fe[b]) for b in best],
                     "mac": [float(v) for v in mac],
                     "relative_difference": [float((fe[b] - a) / a) for a, b in zip(f[0][:r], best)],
                     "note": "per analytic mode the FE mode of the most similar motion of P (the mass-weighted MAC "
                             "on the platform's M)"}
    return out


def mode_rows(modes: dict[str, Any]) -> list[list[str]]:
    """Rows (mode, analytic, fem, relative, effective masses x .. rz) of the text and Markdown
    tables; a rigid direction's row reads "rigid" in both models."""
    from compare.outputs.table import num

    an, fe, rel, eff = modes["analytic"], modes["fem"], modes["relative_difference"], modes["fem_effective_mass"]
    free = min(len(an), 6 - modes["rigid_directions"])
    rows = []
    for i in range(max(free, len(fe))):
        rows.append([str(i + 1), num(an[i] if i < free else None, ".6g"), num(fe[i] if i < len(fe) else None, ".6g"),
                     num(rel[i] if i < len(rel) else None, ".2e"),
                     *(num(v, ".4g") for v in (eff[i] if i < len(eff) else [None] * 6))])
    rows += [[str(i + 1), "rigid", "rigid", "", *[""] * 6] for i in range(max(free, len(fe)), len(an))]
    return rows


def mode_blocks(modes: dict[str, Any]) -> list:
    """The report blocks (compare.outputs.table) of a pose's ``modes``."""
    header = ["mode", "analytic (Hz)", "fem (Hz)", "relative", "eff. x (kg)", "y (kg)", "z (kg)", "rx (kg m2)",
              "ry (kg m2)", "rz (kg m2)"]
    title = "Natural frequencies (Hz): the rigid platform on the machine's K at P, massless legs (both models)"
    return [("text", modes["note"].split("\n")), ("table", title, header, mode_rows(modes))]


def mode_csv(report: dict[str, Any]) -> str:
    """The long-format CSV rows of the frequencies (case, model, f<k>, value, Hz; a rigid
    direction's value empty), to append to the report's CSV."""
    import csv
    import io

    from compare.outputs.table import csv_number

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    for name in ("analytic", "fem"):
        for i, f in enumerate(report["modes"][name]):
            writer.writerow([report["case"], name, f"f{i + 1}", csv_number(f), "Hz"])
    return buffer.getvalue()


def sweep_lowest(sweep, progress=None) -> dict[str, Any]:
    """Per point of a lower-mobility sweep (a LowerSweep) the lowest frequency of both models
    (Hz, None where the point is invalid): the analytic one from the batched C at every valid
    point at once, the FE one from a modal solve per valid point.  The keys of
    :func:`compare.studies.dynamics.sweep_lowest`, and ``rigid_directions``."""
    case = sweep.case
    require_masses(case)
    points = len(sweep.poses)
    an_full, fe_full, k = np.full(points, np.nan), np.full(points, np.nan), 0
    if sweep.analytic is not None:
        f, _, _, k = analytic_modes(sweep.analytic, case.masses, LowerMobilityModel(case).length_scale)
        an = f[:, 0]
        fe = np.empty(len(an))
        for i in range(len(an)):
            fe[i] = fem_modes(case, sweep.analytic, 1, i)[0].frequencies[0]
            if progress is not None:
                progress(1)
        an_full[sweep.valid], fe_full[sweep.valid] = an, fe
    valid = np.isfinite(an_full)
    rel = np.abs(fe_full - an_full)[valid] / an_full[valid]
    return {"analytic": _listed(an_full), "fem": _listed(fe_full), "masses": case.masses.describe(),
            "legs_massless": True, "rigid_directions": int(k),
            "lowest": {"analytic": float(an_full[valid].min()) if valid.any() else None,
                       "fem": float(fe_full[valid].min()) if valid.any() else None},
            "max_relative_difference": float(rel.max()) if rel.size else None}


def pose_renderers(reports):
    """(text, csv, markdown) of a pose report of ``reports`` (compare.studies.lower_report), each
    followed by the frequencies where the report has ``modes``: report -> str (csv: no argument
    needed beyond the report, as the console's renderers)."""
    from compare.outputs.table import render_blocks_markdown, render_blocks_text

    def text(report):
        body = reports.render_text(report)
        return body + "\n" + render_blocks_text(mode_blocks(report["modes"])) if report.get("modes") else body

    def markdown(report):
        body = reports.render_markdown(report)
        return (body + "\n" + render_blocks_markdown(mode_blocks(report["modes"]), "Natural frequencies")
                if report.get("modes") else body)

    def csv_text(report):
        return reports.render_csv(report) + (mode_csv(report) if report.get("modes") else "")

    return text, csv_text, markdown


def sweep_lines(modes: dict[str, Any]) -> list[str]:
    """The text lines of a sweep's lowest frequencies (:func:`compare.studies.dynamics.mode_lines`),
    and the rigid directions."""
    from compare.studies.dynamics import mode_lines

    if modes["lowest"]["analytic"] is None:
        return ["lowest natural frequency: no valid point"]
    out = mode_lines(modes)
    if modes["rigid_directions"]:
        k = modes["rigid_directions"]
        out.append(f"the machine carries {k} wrench(es) rigidly: the frequencies are those of its constrained system "
                   f"({6 - k} modes; the rigid directions have none)")
    return out


def sweep_renderers(sweeps, sweep):
    """(text, csv, markdown) of a lower-mobility sweep summary of ``sweeps``
    (compare.studies.lower_sweep), with the lowest frequencies where the summary has ``modes``
    (the points CSV with the ``f1_analytic_Hz``, ``f1_fem_Hz`` columns)."""
    from compare.studies.dynamics import with_mode_columns

    def text(s):
        body = sweeps.render_text(s)
        return body + "\n" + "\n".join(sweep_lines(s["modes"])) + "\n" if s.get("modes") else body

    def markdown(s):
        body = sweeps.render_markdown(s)
        return body + "\n" + "".join(f"{line}  \n" for line in sweep_lines(s["modes"])) if s.get("modes") else body

    def csv_text(s):
        return with_mode_columns(sweeps.points_csv(sweep), s.get("modes"))

    return text, csv_text, markdown


def write_pose_modes(folder, result, n_modes: int, stem: str) -> list:
    """``<stem>_modes.pvd`` with ``<stem>_modes_mode_NN.vtu``: the FE frame's mode shapes
    (:func:`compare.studies.spatial_dynamics.write_mode_shapes`)."""
    from compare.outputs.vtk_fields import case_fields
    from compare.studies.spatial_dynamics import write_mode_shapes

    modal, frame = fem_modes(result.case, result.analytic, n_modes)
    return write_mode_shapes(folder, modal, frame, f"{stem}_modes", case_fields(result.case))


__all__ = ["add_masses", "analytic_modes", "fem_modes", "free_twists", "mode_blocks", "mode_csv", "pose_modes",
           "pose_renderers", "require_masses", "sweep_lines", "sweep_lowest",
           "sweep_renderers", "write_pose_modes"]
