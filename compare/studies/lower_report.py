"""The pose report of a spatial machine of lower mobility (3-PRS, Delta, Orthoglide, Tricept): one
JSON-ready dict and its text, Markdown and CSV renderings, all made from it.

What it holds (SI throughout the dict; rotations in rad, degrees only on display):

- ``pose`` the independent coordinates the case set, ``pose_solved`` all six, ``parasitic`` the
  dependent ones the legs set (a 3-PRS's x, y, rz; a Delta's rx = ry = rz = 0; a Tricept's
  rx, ry, rz);
- per model (``analytic``: the leg-chain reduction; ``fem``: the FE frame) the 6x6 ``compliance``
  C at P, the ``stiffness`` K = C^-1 -- null where the machine carries some wrench rigidly, the
  wrenches listed in ``rigid_wrenches`` (a rigid direction is reported as rigid, never as a huge
  number or 0) -- the ``displacement`` (dx .. rz) under the wrench, and the ``blocks`` in the leg
  coordinates (:func:`analytic.spatial.lower.direction_blocks`): C_s = W^T C W, its actuated and
  constrained 3x3 blocks and their inverses, and ``leg_deflection`` W^T (C w): the motions along
  the drives' and the constraints' unit wrenches under the load (the constrained ones are the
  parasitic motions a Jacobian-only model does not see); ``indices``: the translational and
  rotational blocks of C, their principal compliances and directions, and the worst-case
  deflection and rotation over the force/moment spec (``spec:``, else the case's wrench magnitudes)
  (:mod:`compare.studies.lower_indices`);
- ``reference`` and ``reference_mismatch``: the case's reference columns against both models
  (:mod:`compare.studies.lower_reference`: "shown, not compared" at another pose or wrench);
- ``spec`` and ``indices``: the specification and every local index of a spatial machine
  (:mod:`compare.studies.lower_spec`: {analytic, fem, relative_difference, unit} per index,
  ``within_spec``, the ``rigid`` and ``undefined`` ones named where a wrench is carried rigidly);
- ``difference``: |FE - analytic| of the displacement (relative to the largest translation, and
  rotation or translation / L), of C and K (largest entry difference over the largest entry) and
  ``max_relative`` (``--check``).
"""
from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from compare.casefiles.axes import DEFLECTION_NAMES, POSE_NAMES, WRENCH_NAMES
from compare.casefiles.case import Case, reference_mismatch
from compare.models.lower import LowerAnalysis, LowerMobilityModel
from compare.outputs.table import csv_number, num, render_blocks_markdown, render_blocks_text, shown
from compare.studies.difference import relative_displacement_difference, relative_matrix_difference
from compare.studies import lower_reference
from compare.studies.lower_indices import index_csv_rows, index_rows, pose_indices
from compare.studies.lower_spec import RIGID_RTOL

FE_MISSING = ("the FE model of a machine of lower mobility (compare/models/lower_frame.py) is not on this branch "
              "yet: only the analytic model is reported")
LABELS = {"dx": "dx (m)", "dy": "dy (m)", "dz": "dz (m)", "rx": "rx (deg)", "ry": "ry (deg)", "rz": "rz (deg)"}


@dataclass(frozen=True)
class LowerResult:
    """What a lower-mobility case produced: the analytic model and the FE model's compliance and
    displacement (``fem`` None where the FE model is not on this branch)."""

    case: Case
    analytic: LowerAnalysis
    fem: Any


def run_lower(case: Case, views: bool = False) -> LowerResult:
    """Both models of ``case`` at its pose (raises PoseError, MechanismError as the models do);
    ``views``: the FE frame and solution kept (for the VTK files and the figure)."""
    machine = LowerMobilityModel(case)
    analytic = machine.analyze(case.pose)
    fem = machine.fem(analytic.config, keep=views) if machine.fem_available() else None
    if fem is not None and not bool(np.all(fem.ok)):
        raise ValueError("the FE model of the machine is a mechanism or ill-conditioned at the pose: no number of it "
                         "is reported")
    return LowerResult(case, analytic, fem)


def model_entry(compliance, displacement, analytic: LowerAnalysis, length: float, own=None) -> dict[str, Any]:
    """One model's keys at the pose (the module docstring).  ``own``: the model's own (K (6, 6),
    rigid wrenches (6, k)) -- the analytic model's --, else the wrenches C maps to no motion and
    K = C^-1 where there are none."""
    C = np.asarray(compliance, dtype=float)
    if own is None:
        rigid = _rigid_wrenches(C, length)
        K = None if rigid else np.linalg.inv(C).tolist()
    else:
        W = np.asarray(own[1], dtype=float)
        rigid = [(w / np.linalg.norm(w)).tolist() for w in W.T]
        K = None if rigid else np.asarray(own[0], dtype=float).tolist()
    b = analytic.blocks(C[None])
    s = b["C_s"][0]
    Wt = np.concatenate([analytic.actuation[0], analytic.constraint[0]], axis=1).T
    leg = Wt @ np.asarray(displacement, dtype=float)

    def inverse(block):
        return None if np.linalg.eigvalsh(0.5 * (block + block.T))[0] <= 1e-12 * np.abs(block).max() else \
            np.linalg.inv(block).tolist()

    return {"compliance": C.tolist(), "stiffness": K, "rigid_wrenches": rigid,
            "displacement": np.asarray(displacement, dtype=float).tolist(),
            "blocks": {"C_s": s.tolist(), "C_actuated": s[:3, :3].tolist(), "C_constrained": s[3:, 3:].tolist(),
                       "K_actuated": inverse(s[:3, :3]), "K_constrained": inverse(s[3:, 3:])},
            "leg_deflection": {"actuated": leg[:3].tolist(), "constrained": leg[3:].tolist()}}


def _rigid_wrenches(C, length: float) -> list[list[float]]:
    """The unit wrenches (forces times ``length`` against moments) C maps to no motion: the
    directions the machine carries rigidly; [] where C is regular."""
    D = np.array([1.0] * 3 + [length] * 3)
    S = D[:, None] * C * D[None, :]  # twists (m, rad L) per wrenches (N, N m / L)
    w, V = np.linalg.eigh(0.5 * (S + S.T))
    null = w <= RIGID_RTOL * max(abs(w[-1]), np.finfo(float).tiny)
    return [(v / np.linalg.norm(v)).tolist() for v in (D[:, None] * V[:, null]).T]


def _ellipsoids(compliance: dict[str, np.ndarray]) -> dict[str, Any]:
    """JSON ``compliance_ellipsoids`` as a full-mobility pose report's
    (:func:`compare.studies.indices.ellipsoids_at_pose`): per model (1, 6, 6) C, the translational
    and rotational ``semi_axes`` (largest first; m/N, rad/(N m)), their unit ``axes`` (ground axes,
    largest component positive) and ``unit``; a rigid direction's semi-axis is 0 (C is 0 there)."""
    from analytic.spatial import indices as spatial

    out: dict[str, Any] = {}
    for model, C in compliance.items():
        found = spatial.ellipsoids(np.asarray(C, dtype=float))
        out[model] = {kind: {"semi_axes": axes[0].tolist(), "axes": np.swapaxes(vectors, 1, 2)[0].tolist(),
                             "unit": "m/N" if kind == "translational" else "rad/(N m)"}
                      for kind, (axes, vectors) in found.items()}
    return out


def build_lower_report(result: LowerResult) -> dict[str, Any]:
    """The JSON object of a lower-mobility case's pose (the module docstring)."""
    case, an = result.case, result.analytic
    machine = LowerMobilityModel(case)
    L = machine.length_scale
    full = dict(zip(POSE_NAMES[6], map(float, an.poses[0])))
    models = {"analytic": model_entry(an.compliance[0], an.displacement[0], an, L, (an.stiffness[0], an.rigid[0]))}
    if result.fem is not None:
        models["fem"] = model_entry(result.fem.compliance[0], result.fem.displacement[0], an, L)
    from compare.studies.indices import spec_dict
    from compare.studies.lower_spec import local_at_pose

    spec = spec_dict(case)
    for entry in models.values():
        entry["indices"] = pose_indices(entry["compliance"], case.wrench, (spec["force"], spec["moment"]))
    config = an.config
    report: dict[str, Any] = {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "machine": machine.description(),
        "pose": dict(zip(machine.pose_names, map(float, case.pose))),
        "pose_solved": full,
        "parasitic": {k: full[k] for k in machine.dependent_names},
        "wrench": dict(zip(WRENCH_NAMES[6], map(float, case.wrench))),
        "inverse_kinematics": {"branch": case.branch, "q": machine.joint_values(config)[0].tolist(),
                               "units": machine.joint_units()},
        "margins": {"constraint": float(config.constraint_margin[0]), "parallel": float(config.parallel_margin[0])},
        "bar_model": machine.bar_model,
        "fem_options": {"elements_per_bar": case.fem.elements_per_bar},
        "fem_stiffness_ratio": None if result.fem is None else float(result.fem.stiffness_ratio[0]),
        "fem_note": None if result.fem is not None else FE_MISSING,
        "models": models,
        "difference": None if result.fem is None else difference(models["analytic"], models["fem"], L),
    }
    report["reference"] = case.reference
    report["reference_mismatch"] = reference_mismatch(case)
    report["spec"] = spec
    own = {"analytic": (an.compliance[:1], an.stiffness[:1])}
    if result.fem is not None:
        own["fem"] = (np.asarray(result.fem.compliance[:1], dtype=float), None)
    report["indices"] = local_at_pose(case, own)
    report["compliance_ellipsoids"] = _ellipsoids({k: c for k, (c, _) in own.items()})
    if case.masses is not None:
        report["self_weight"] = self_weight(case, an, result.fem)
    report["summary"] = summary_lines(report)
    return report


def difference(analytic: dict[str, Any], fem: dict[str, Any], length: float) -> dict[str, Any]:
    """|FE - analytic| and the relative differences (the module docstring)."""
    d_an, d_fe = np.array(analytic["displacement"]), np.array(fem["displacement"])
    rel_d = relative_displacement_difference(d_an, d_fe, length)[0]
    out_abs: dict[str, Any] = {"displacement": np.abs(d_fe - d_an).tolist()}
    out_rel: dict[str, Any] = {"displacement": rel_d.tolist()}
    for key in ("compliance", "stiffness"):
        if analytic[key] is None or fem[key] is None:
            out_abs[key] = out_rel[key] = None if analytic[key] is None and fem[key] is None else math.inf
            continue
        a, f = np.array(analytic[key]), np.array(fem[key])
        out_abs[key] = float(np.max(np.abs(f - a)))
        out_rel[key] = float(relative_matrix_difference(a, f)[0])
    values = [float(rel_d.max())] + [v for v in (out_rel["compliance"], out_rel["stiffness"]) if v is not None]
    return {"absolute": out_abs, "relative": out_rel, "max_relative": max(values)}


def self_weight(case: Case, analytic: LowerAnalysis, fem) -> dict[str, Any]:
    """The deflection of P under the weight of the rigid bodies on the platform (a wrench at P;
    the legs are massless in both models): C w_g of each model."""
    from analytic.spatial.inertia import weight_wrench
    from analytic.spatial.kinematics import rotation_matrices

    masses = case.masses
    W = weight_wrench(masses.bodies, rotation_matrices(analytic.poses[:1, 3:]), masses.gravity)[0]
    out = {"wrench_of_the_platform_weight": W.tolist(), "gravity": list(masses.gravity),
           "analytic": (analytic.compliance[0] @ W).tolist()}
    if fem is not None:
        out["fem"] = (np.asarray(fem.compliance[0]) @ W).tolist()
    return out


def summary_lines(report: dict[str, Any]) -> list[str]:
    """The answer first: FE against analytic, the rigid directions, the parasitic motions."""
    m = report["machine"]
    lines = []
    if report["difference"] is None:
        lines.append(f"Analytic model only: {report['fem_note']}.")
    else:
        lines.append(f"FE = analytic to {num(report['difference']['max_relative'], '.1e')} (largest relative "
                     "difference over dx, dy, dz, rx, ry, rz, C and K, every direction, the constrained ones included).")
    rigid = report["models"]["analytic"]["rigid_wrenches"]
    if rigid:
        lines.append(f"The analytic model carries {len(rigid)} wrench direction(s) rigidly (rigid parts): K is infinite "
                     "there and not reported; C is 0 along them.")
    lines += lower_reference.summary_lines(report)
    parasitic = ", ".join(f"{k} = {shown(k, v) if k.startswith('r') else v:.6g}{' deg' if k.startswith('r') else ' m'}"
                          for k, v in report["parasitic"].items())
    legs = f" ({m['legs'][0]} legs)" if m["kind"] == "Delta" else ""
    lines.append(f"A {m['kind']}{legs} of {m['dof']} DOF: the pose sets {', '.join(m['pose_keys'])}; its legs set {parasitic}.")
    return lines


def _rows6(matrix, names) -> list[list[str]]:
    return [[n] + [num(v, ".4e") for v in row] for n, row in zip(names, matrix)]


def report_blocks(report: dict[str, Any]) -> list:
    """The report as text blocks and tables (render_blocks_text / _markdown)."""
    models = report["models"]
    names = DEFLECTION_NAMES[6]
    pose = ", ".join(f"{k} = {v:.6g} m" if not k.startswith("r") else f"{k} = {math.degrees(v):.6g} deg"
                     for k, v in report["pose_solved"].items())
    ik = report["inverse_kinematics"]
    blocks: list = [("text", report["summary"]),
                    ("text", [f"Pose (solved): {pose}",
                              f"Actuated joints (branch {ik['branch'] or '(one)'}): " + ", ".join(
                                  f"q{k + 1} = {v:.6g} {u}" for k, (v, u) in enumerate(zip(ik["q"], ik["units"]))),
                              f"Margins (s_min / s_max of the wrenches): constraint {report['margins']['constraint']:.3g}, "
                              f"parallel {report['margins']['parallel']:.3g}"])]
    header = ["quantity", *models] + (["|fem - analytic|", "relative"] if report["difference"] else [])
    rows = []
    for i, q in enumerate(names):
        row = [LABELS[q]] + [num(shown(q, m["displacement"][i]), ".6e") for m in models.values()]
        if report["difference"]:
            d = report["difference"]
            row += [num(shown(q, d["absolute"]["displacement"][i]), ".2e"), num(d["relative"]["displacement"][i], ".2e")]
        rows.append(row)
    blocks.append(("table", "Deflection of P under the wrench (rotations about the ground axes)", header, rows))
    against = lower_reference.reference_block(report)
    if against is not None:
        blocks.append(against)
    legs = [f"actuated {k + 1}" for k in range(3)] + [f"constrained {k + 1}" for k in range(3)]
    blocks.append(("table", "Deflection along the legs' unit wrenches, W^T d (m; rad for a couple)", ["direction", *models],
                   [[n] + [num(m["leg_deflection"]["actuated" if i < 3 else "constrained"][i % 3], ".6e")
                           for m in models.values()] for i, n in enumerate(legs)]))
    for name, m in models.items():
        blocks.append(("table", f"C at P, {name} (m/N, rad/(N m); rows dx .. rz, columns fx .. mz)",
                       ["", *WRENCH_NAMES[6]], _rows6(m["compliance"], names)))
        if m["stiffness"] is None:
            blocks.append(("text", [f"K, {name}: rigid along {len(m['rigid_wrenches'])} wrench direction(s) -- not "
                                    "reported (infinite there)"]))
        else:
            blocks.append(("table", f"K at P, {name} (N/m, N/rad, N m/rad)", ["", *names],
                           _rows6(m["stiffness"], WRENCH_NAMES[6])))
        b = m["blocks"]
        rows = [[f"C_actuated {k + 1}"] + [num(v, ".4e") for v in row] for k, row in enumerate(b["C_actuated"])]
        rows += [[f"C_constrained {k + 1}"] + [num(v, ".4e") for v in row] for k, row in enumerate(b["C_constrained"])]
        blocks.append(("table", f"Blocks in the leg coordinates, {name} (C_s = W^T C W)", ["block", "1", "2", "3"], rows))
        if "indices" in m:
            spec = m["indices"]["spec"]
            blocks.append(("table", f"Stiffness indices, {name}: principal compliances (eigenvalues of C_tt, C_rr) and "
                                    f"worst cases over |f| <= {spec['force']:.6g} N, |m| <= {spec['moment']:.6g} N m "
                                    f"({spec['worst_case_method']}); directions in the ground axes",
                           ["quantity", "value", "x", "y", "z"], index_rows(m["indices"], lambda v: num(v, ".4e"))))
    if "indices" in report:
        from compare.studies.indices import spec_line
        from compare.studies.lower_spec import index_table

        blocks.append(("table", "Local stiffness indices (as a spatial machine's; " + spec_line(report["spec"]).replace(
            "\n", " ") + ")", *index_table(report["indices"], lambda v: num(v, ".4e"))))
    if report["difference"]:
        rel = report["difference"]["relative"]
        blocks.append(("table", "", ["matrix", "max |dM| / max |M|"],
                       [["C", num(rel["compliance"], ".2e")], ["K", num(rel["stiffness"], ".2e")]]))
    if "self_weight" in report:
        sw = report["self_weight"]
        blocks.append(("table", "Deflection under the platform's own weight", ["quantity", *[k for k in models if k in sw]],
                       [[LABELS[q]] + [num(shown(q, sw[k][i]), ".6e") for k in models if k in sw]
                        for i, q in enumerate(names)]))
    return blocks


def render_text(report: dict[str, Any]) -> str:
    head = report["case"] + (f"  ({report['file']})" if report.get("file") else "")
    return render_blocks_text([("text", [head])] + report_blocks(report))


def render_markdown(report: dict[str, Any]) -> str:
    return render_blocks_markdown(report_blocks(report), report["case"])


def render_csv(report: dict[str, Any]) -> str:
    """Long-format CSV: one row per (model, quantity), SI (rotations in rad); C and K entries as
    C_dx_fx ..., K absent where rigid."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["case", "model", "quantity", "value", "unit"])
    units = {q: ("m" if q.startswith("d") else "rad") for q in DEFLECTION_NAMES[6]}
    for name, m in report["models"].items():
        for q, v in zip(DEFLECTION_NAMES[6], m["displacement"]):
            writer.writerow([report["case"], name, q, csv_number(v), units[q]])
        for i, q in enumerate(DEFLECTION_NAMES[6]):
            for j, f in enumerate(WRENCH_NAMES[6]):
                writer.writerow([report["case"], name, f"C_{q}_{f}", csv_number(m["compliance"][i][j]), ""])
        if m["stiffness"] is not None:
            for i, f in enumerate(WRENCH_NAMES[6]):
                for j, q in enumerate(DEFLECTION_NAMES[6]):
                    writer.writerow([report["case"], name, f"K_{f}_{q}", csv_number(m["stiffness"][i][j]), ""])
        for q, v, unit in (index_csv_rows(m["indices"]) if "indices" in m else ()):
            writer.writerow([report["case"], name, q, csv_number(v), unit])
    for name in report["models"]:  # the local indices as a spatial machine's report writes them
        for q, entry in report.get("indices", {}).items():
            if q == "within_spec":
                writer.writerow([report["case"], name, "within_spec", int(entry[name]), "1"])
            elif q not in ("rigid", "undefined") and entry[name] is not None:
                writer.writerow([report["case"], name, q, csv_number(entry[name]), entry["unit"]])
    for k, v in report["parasitic"].items():
        writer.writerow([report["case"], "kinematics", k, csv_number(v), "rad" if k.startswith("r") else "m"])
    for row in lower_reference.csv_rows(report):
        writer.writerow(row)
    return buffer.getvalue()

