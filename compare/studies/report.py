"""The report of a case: one JSON-ready dict, and its text, Markdown and CSV renderings.

The dict is the interface scripts rely on (docs/cli.md, "JSON output"); every rendering is made from
it, so all formats show the same numbers.  SI throughout the dict (dphi in rad); the renderings
show dphi in degrees and say so.
"""
from __future__ import annotations

import csv
import io
import math
from typing import Any

import numpy as np

from analytic.compliance import COMPONENTS

from compare.studies.difference import difference
from compare.studies.pose import CaseResult
from compare.casefiles.case import reference_columns, reference_mismatch
from compare.models.machine import machine_of
from compare.outputs.table import csv_number, markdown_table, md_escape, num, shown, text_table

QUANTITY_LABELS = {"dy": "dy (m)", "dz": "dz (m)", "dphi": "dphi (deg)"}
SPATIAL_LABELS = {"dx": "dx (m)", "dy": "dy (m)", "dz": "dz (m)", "rx": "rx (deg)", "ry": "ry (deg)", "rz": "rz (deg)"}
"""A spatial machine's deflection: P's translation and the platform's small rotation about the
ground axes."""
PAPER_PAIRING = {"theoretical": "analytic", "fea": "fem"}
"""Which of our models each paper column is set against."""


def quantities(report: dict[str, Any]) -> tuple[str, ...]:
    """The deflection's components in this report: dy, dz, dphi -- dy, dz for a point platform;
    dx, dy, dz, rx, ry, rz for a spatial machine."""
    from compare.casefiles.axes import DEFLECTION_NAMES

    return DEFLECTION_NAMES[len(next(iter(report["models"].values()))["displacement"])]


def label(quantity: str, n_dof: int) -> str:
    """A deflection component's label with its unit as shown ("dphi (deg)", "rx (deg)")."""
    return (SPATIAL_LABELS if n_dof == 6 else QUANTITY_LABELS)[quantity]


def pose_text(pose: dict[str, float]) -> str:
    """"y = .. m, z = .. m, phi = .. deg" of a report's pose (no phi for a point platform;
    x, y, z, rx, ry, rz for a spatial machine's)."""
    if "x" in pose:
        return (", ".join(f"{k} = {pose[k]:g} m" for k in ("x", "y", "z")) + ", "
                + ", ".join(f"{k} = {math.degrees(pose[k]):g} deg" for k in ("rx", "ry", "rz")))
    text = f"y = {pose['y']:g} m, z = {pose['z']:g} m"
    return text + (f", phi = {math.degrees(pose['phi']):g} deg" if "phi" in pose else "")


def model_dict(analysis, index: int = 0, force_names=("F_A", "F_B", "F_Cy"),
               actuator_names=("f_N1", "f_N2", "f_N3")) -> dict[str, Any]:
    """Report keys of one model (analytic or FE analysis) at pose ``index``: SI, dphi in rad.
    ``force_names``, ``actuator_names``: the case's (:attr:`compare.casefiles.case.Case.force_names`)."""
    F = analysis.joint_forces[index]
    K = np.asarray(analysis.stiffness[index], dtype=float)
    components = getattr(analysis, "components", COMPONENTS)
    moves = 3 if len(K) == 6 else 2  # the translational block: K_xyz in space, K_yz in the plane
    out = {
        "displacement": analysis.displacement[index].tolist(),
        "compliance": analysis.compliance[index].tolist(),
        "stiffness": K.tolist(),
        "translational_stiffness_eigenvalues": np.linalg.eigvalsh(0.5 * (K[:moves, :moves]
                                                                          + K[:moves, :moves].T)).tolist(),
        "joint_forces": dict(zip(force_names, map(float, F))),
        "nut_forces": dict(zip(actuator_names, map(float, analysis.nut_forces[index]))),
        "energies": dict(zip(components, map(float, analysis.energies[index]))),
        "energy_shares": dict(zip(components, map(float, analysis.energy_shares[index]))),
    }
    if len(K) == 6:  # N m/rad, of the rotational block K_rr (the rotations' stiffness with P held)
        out["rotational_stiffness_eigenvalues"] = np.linalg.eigvalsh(0.5 * (K[3:, 3:] + K[3:, 3:].T)).tolist()
    return out


def build_report(result: CaseResult) -> dict[str, Any]:
    """The JSON object of a case (docs/cli.md, "JSON output")."""
    from compare.casefiles.axes import POSE_NAMES, WRENCH_NAMES

    case = result.case
    machine = machine_of(case)
    n_dof = machine.n_dof
    names = (case.force_names, case.actuator_names)
    models = {"analytic": model_dict(result.analytic, 0, *names), "fem": model_dict(result.fem, 0, *names)}
    report: dict[str, Any] = {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "pose": dict(zip(POSE_NAMES[n_dof], map(float, case.pose))),
        "wrench": dict(zip(WRENCH_NAMES[n_dof], map(float, case.wrench))),
        "bar_model": machine.bar_model,
        "machine": machine.description(),
        "inverse_kinematics": {
            "solutions": [{"branch": s.branch, "q": s.q[0].tolist()} for s in result.solutions],
            "units": machine.joint_units(),
            "selected": case.branch,
        },
        "force_analysis": {"condition_number": float(result.analytic.condition[0])},
        "serial_margin_deg": _serial_margin(machine, result) if machine.reports_serial_margin else None,
        "fem_options": {"elements_per_bar": case.fem.elements_per_bar, "taper": case.fem.taper},
        "fem_stiffness_ratio": float(result.fem.stiffness_ratio[0]),
        "models": models,
        "difference": difference(models["analytic"], models["fem"],
                                 machine.length_scale),
        "reference": case.reference,
        "reference_mismatch": reference_mismatch(case),
    }
    from compare.studies.small_displacement import pose_entry

    report["small_displacement"] = pose_entry({name: m["displacement"] for name, m in models.items()},
                                              machine.length_scale)
    from compare.studies import indices as stiffness_indices

    report["spec"] = stiffness_indices.spec_dict(case)
    # chosen by the DOF count: analytic.indices (2 x 2, 3 x 3) or analytic.spatial.indices (6 x 6)
    report["indices"] = stiffness_indices.local_at_pose(case, result)
    if n_dof == 6:
        report["compliance_ellipsoids"] = stiffness_indices.ellipsoids_at_pose(result)
    report["summary"] = summary_lines(report)
    return report


def _serial_margin(machine, result: CaseResult) -> list[float | None]:
    """Per leg, the angle (deg) of the analysed solution from its serial singularity (a crank and
    its bar aligned, a PRR bar normal to its rail); None for legs without one (RPR, PPR)."""
    angles = np.degrees(machine.serial_margin(result.analytic.config)[0])
    return [None if not np.isfinite(a) else float(a) for a in angles]


def _relative(value: float, reference: float) -> float:
    """(value - reference) / |reference|; NaN (shown "-") against a zero reference."""
    return (value - reference) / abs(reference) if reference != 0 else math.nan


def _percent(share):
    return None if share is None else 100.0 * share


def _paper_columns(report: dict[str, Any]) -> list[tuple[str, str]]:
    """(paper column, our model set against it) for each reference column."""
    models = report["models"]
    out = []
    for column in reference_columns(report["reference"]):
        ours = PAPER_PAIRING.get(column, "analytic")
        out.append((column, ours if ours in models else "analytic"))
    return out


def _reference_word(report: dict[str, Any]) -> str:
    """What the reference columns are called: the paper's (a planar case's, as the 2PRR-PPR's
    reports always said), the reference's for a spatial machine."""
    return "the reference" if len(quantities(report)) == 6 else "the paper"


def _paper_name(report: dict[str, Any]) -> str:
    return report["reference"].get("source") or "the reference"


COLUMN_NAMES = {"theoretical": "theoretical", "fea": "FEA"}


def _side(lo: float, hi: float) -> str:
    """How a range of percentages stands: "35-42 % below", "0.1-0.2 % below", "-1.2 % to +0.4 % from"."""
    def show(a: float, b: float) -> str:
        digits = 0 if min(a, b) >= 10 else 1
        a_text, b_text = f"{a:.{digits}f}", f"{b:.{digits}f}"
        return a_text if a_text == b_text else f"{a_text}-{b_text}"
    if hi < 0:
        return f"{show(-hi, -lo)} % below"
    if lo > 1000:  # far above: as factors
        a, b = 1 + lo / 100, 1 + hi / 100
        return f"{a:.2g}-{b:.2g} times" if f"{a:.2g}" != f"{b:.2g}" else f"{a:.2g} times"
    if lo > 0:
        return f"{show(lo, hi)} % above"
    return f"{lo:+.1f} % to {hi:+.1f} % from"


def summary_lines(report: dict[str, Any]) -> list[str]:
    """The answer first: how far FE is from analytic, and how both stand against the paper."""
    worst = report["difference"]["max_relative"]
    lines = [f"FE = analytic to {num(worst, '.1e')} (largest relative difference over "
             f"{', '.join(quantities(report))}, the joint forces, C and K)."]
    if report.get("small_displacement") and not report["small_displacement"]["ok"]:
        from compare.studies.small_displacement import line

        lines.append(line(report["small_displacement"]))
    if report["reference_mismatch"]:
        lines.append(f"The reference columns belong to another {report['reference_mismatch']}: shown, not compared.")
    else:
        parts = []
        for column, ours in _paper_columns(report):
            ref = report["reference"][column]
            names = ("analytic", "fem") if worst < 1e-6 else (ours,)
            rel = [100 * _relative(report["models"][name]["displacement"][i], ref[q])
                   for i, q in enumerate(quantities(report)) if q in ref for name in names]
            rel = [r for r in rel if math.isfinite(r)]
            if rel:
                label = COLUMN_NAMES.get(column, column)
                parts.append(f"{_side(min(rel), max(rel))} {_reference_word(report) + chr(39) + 's' if not parts else 'its'} "
                             f"{label} column")
        if parts:
            who = "Both are" if worst < 1e-6 else "The paired model is"
            lines.append(f"{who} {' and '.join(parts)} ({_paper_name(report)}).")
    if report["reference"].get("note"):
        lines.append(report["reference"]["note"].strip())
    ratio = report.get("fem_stiffness_ratio")
    if ratio is not None and ratio > 1e6 and math.isfinite(ratio):
        lines.append(f"The FE model's stiffness ratio is {ratio:.1e}: its stiffnesses are far apart, so the FE "
                     f"results carry rounding of about {max(ratio * 1.1e-19, 2.2e-16):.0e} (solved again in long "
                     "double) -- a numerical, not a modelling, difference.")
    return lines


def model_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """The deflection of P by both models and their difference."""
    models = report["models"]
    diff = report["difference"]
    header = ["quantity", *models, "|fem - analytic|", "relative"]
    rows = []
    names = quantities(report)
    for i, q in enumerate(names):
        row = [label(q, len(names))] + [num(shown(q, m["displacement"][i]), ".6e") for m in models.values()]
        row += [num(shown(q, diff["absolute"]["displacement"][i]), ".2e"), num(diff["relative"]["displacement"][i], ".2e")]
        rows.append(row)
    return header, rows


def paper_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Each paper column and the difference of the model set against it (Table 3 style); only
    the columns where the reference belongs to the case's pose and wrench are differenced."""
    models = report["models"]
    compare = not report["reference_mismatch"]
    header = ["quantity"]
    for column, ours in _paper_columns(report):
        header += [f"{_reference_word(report).split()[-1]} {column}"] + ([f"{ours} - {column}"] if compare else [])
    rows = []
    for i, q in enumerate(quantities(report)):
        row = [label(q, len(quantities(report)))]
        for column, ours in _paper_columns(report):
            ref = report["reference"][column].get(q)
            row.append(num(None if ref is None else shown(q, ref), ".4e"))
            if compare:
                row.append("-" if ref is None else num(100 * _relative(models[ours]["displacement"][i], ref),
                                                       "+.2f", " %"))
        rows.append(row)
    return header, rows


def ik_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Table 2 style: the four solutions, the selected one marked with *."""
    ik = report["inverse_kinematics"]
    rows = []
    for n, sol in enumerate(ik["solutions"], start=1):
        mark = "*" if sol["branch"] == ik["selected"] else " "
        rows.append([f"{mark} #{n}", sol["branch"] or "(one)"] + [num(v, ".4f") for v in sol["q"]])
    units = ik.get("units") or ["m"] * 3
    return ["solution", "branch"] + [f"q{k + 1} ({u})" for k, u in enumerate(units)], rows


def force_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    models = report["models"]
    rel = report["difference"]["relative"]["joint_forces"]
    header = ["joint force (N)", *models, "relative"]
    rows = [[k] + [num(m["joint_forces"][k], ".6f") for m in models.values()] + [num(rel[k], ".2e")]
            for k in models["analytic"]["joint_forces"]]
    return header, rows


def energy_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    models = report["models"]
    header = ["energy share (%)", *models, "energy (J), analytic"]
    rows = [[k] + [num(_percent(m["energy_shares"][k]), ".4f") for m in models.values()]
            + [num(models["analytic"]["energies"][k], ".4e")] for k in models["analytic"]["energies"]]
    return header, rows


def stiffness_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """Eigenvalues of the translational 2x2 block of K (N/m) -- in space of its translational and
    rotational 3x3 blocks (N/m, N m/rad) -- and the largest entry differences."""
    models = report["models"]
    rel = report["difference"]["relative"]
    header = ["stiffness", *models]
    first = next(iter(models.values()))
    block = "K_xyz" if "rotational_stiffness_eigenvalues" in first else "K_yz"
    rows = [[f"eigenvalue {k + 1} of {block} (N/m)"] + [num(m["translational_stiffness_eigenvalues"][k], ".6e")
                                                        for m in models.values()]
            for k in range(len(first["translational_stiffness_eigenvalues"]))]
    if "rotational_stiffness_eigenvalues" in first:
        rows += [[f"eigenvalue {k + 1} of K_rr (N m/rad)"] + [num(m["rotational_stiffness_eigenvalues"][k], ".6e")
                                                             for m in models.values()] for k in range(3)]
    rows.append(["max |dC| / max |C|", "", num(rel["compliance"], ".2e")])
    rows.append(["max |dK| / max |K|", "", num(rel["stiffness"], ".2e")])
    return header, rows


def _body_text(label: str, body: dict[str, Any] | None, at: str) -> str | None:
    """One rigid body of a ``masses`` block: planar (J a number) or spatial (J a 3x3 tensor)."""
    if body is None:
        return None
    J, where = body["J"], body.get(at)
    if not isinstance(J, list):  # planar
        return f"{label} m = {body['m']:g} kg, J = {J:g} kg m^2" + (f" at {where} m" if where is not None else "")
    J = "[" + ", ".join("[" + ", ".join(f"{v:g}" for v in row) + "]" for row in J) + "]"
    return f"{label} m = {body['m']:g} kg, J = {J} kg m^2 about its centre of mass at {where} m (platform frame)"


def mode_sections(modes: dict[str, Any]) -> list:
    """The natural frequencies of both models and the self-weight deflection, as report sections."""
    an, fe, rel = modes["analytic"], modes["fem"], modes["relative_difference"]
    n_eff = len(modes["fem_effective_mass"][0]) if modes["fem_effective_mass"] else 3
    rows = []
    for k in range(max(len(an), len(fe))):
        eff = modes["fem_effective_mass"][k] if k < len(modes["fem_effective_mass"]) else [None] * n_eff
        rows.append([str(k + 1), num(an[k] if k < len(an) else None, ".6g"), num(fe[k] if k < len(fe) else None, ".6g"),
                     num(rel[k] if k < len(rel) else None, ".2e"), *(num(v, ".4g") for v in eff)])
    m = modes["masses"]
    parts = [_body_text("platform", m["platform"], "com"), _body_text("spindle", m["spindle"], "at"),
             f"carriages {m['carriages']:g} kg" if m["carriages"] else None,
             f"bars {m['bar_density']:g} kg/m^3" if m["bar_density"] else None,
             f"cranks {m['crank_density']:g} kg/m^3" if m["crank_density"] else None]
    import textwrap

    masses_text = textwrap.fill(f"masses: {'; '.join(p for p in parts if p)}", 98, subsequent_indent="  ")
    title = ("Natural frequencies (Hz), mode by mode: the analytic model is the rigid platform on its K (massless\n"
             f"legs)\n{masses_text}\n"
             + "\n".join(textwrap.fill(line, 98, subsequent_indent="  ") for line in modes["note"].split("\n")))
    effective = (["eff. mass y (kg)", "z (kg)", "rx (kg m^2)"] if n_eff == 3 else
                 ["eff. x (kg)", "y (kg)", "z (kg)", "rx (kg m2)", "ry (kg m2)", "rz (kg m2)"])  # 100 columns
    out = [(title, (["mode", "analytic", "fem", "relative", *effective], rows))]
    if modes.get("paired"):  # a spatial report: each rigid-platform mode beside the FE mode most like it
        p = modes["paired"]
        out.append(("Each analytic mode beside the FE mode most like it, by the mass-weighted MAC of P's motion\n"
                    "(with leg masses the FE's other modes are the legs' own)",
                    (["analytic mode", "analytic (Hz)", "FE mode", "fem (Hz)", "relative", "MAC"],
                     [[str(k + 1), num(a, ".6g"), "-" if b is None else str(b), num(f, ".6g"), num(r, ".2e"), num(c, ".4f")]
                      for k, (a, b, f, r, c) in enumerate(zip(an, p["fem_mode"], p["fem"], p["relative_difference"],
                                                              p["mac"]))])))
    out.append(weight_section(modes["self_weight"]))
    return out


def weight_section(w: dict[str, Any]):
    """The self-weight deflection of P, both models, as a report section."""
    names = w.get("names", ("dy", "dz", "dphi"))  # a spatial report names its six (dx ... rz)
    rotations = {"dphi", "rx", "ry", "rz"}
    labels = {n: f"{n} ({'deg' if n in rotations else 'm'})" for n in names}
    rows = [[labels[q]] + [num(w[model][i] * (180 / math.pi if q in rotations else 1.0), ".6e")
                           for model in ("analytic", "fem")]
            for i, q in enumerate(names[:len(w["analytic"])])]
    return (f"Deflection of P under the machine's own weight, g = {w['gravity']} m/s^2\n(analytic: the platform "
            "and spindle weight as a wrench at P; FE: every mass given)", (["quantity", "analytic", "fem"], rows))


def index_rows(report: dict[str, Any]) -> tuple[list[str], list[list[str]]]:
    """The local indices at the pose, both models (angles and rotations in deg)."""
    from compare.studies.indices import _unit_shown

    models = [m for m in ("analytic", "fem") if m in report["models"]]
    rows = []
    for name, entry in report["indices"].items():
        if name == "within_spec":
            rows.append(["within the spec"] + ["yes" if entry[m] else "no" for m in models] + [""])
            continue
        factor, unit = _unit_shown(name)
        rows.append([f"{name} ({unit})"] + [num(None if entry[m] is None else factor * entry[m], ".6e") for m in models]
                    + [num(entry.get("relative_difference"), ".2e")])
    return ["index", *models, "relative"], rows


def matrix_rows(name: str, matrix: list[list[float]]) -> tuple[list[str], list[list[str]]]:
    """A 3 x 3 (y, z, phi) or, for a point platform, 2 x 2 (y, z) matrix as table rows; a spatial
    machine's 6 x 6 (x, y, z, rx, ry, rz)."""
    from compare.casefiles.axes import POSE_NAMES

    axes = POSE_NAMES[len(matrix)]
    return [name, *axes], [[row_name] + [num(v, "+.6e") for v in row] for row_name, row in zip(axes, matrix)]


def _sections(report: dict[str, Any]) -> list[tuple[str, tuple[list[str], list[list[str]]]]]:
    w = report["wrench"]
    cond = report["force_analysis"]["condition_number"]
    fem = report["fem_options"]
    margin = report.get("serial_margin_deg")
    margin_text = ""
    if margin and any(m is not None for m in margin):
        margin_text = ("\nangle of each leg of the analysed solution from its serial singularity (deg): "
                       + ", ".join("-" if m is None else f"{m:.2f}" for m in margin))
    machine = report.get("machine")
    fe_text = (f"FE: {fem['elements_per_bar']} {fem['taper']} elements per bar" if not machine or machine.get("beams", True)
               else "FE: springs and rigid links (no beams)")
    sections = [
        (f"Inverse kinematics{'' if report.get('machine') else ' (Table 2)'} at {pose_text(report['pose'])}"
         f"{margin_text}", ik_rows(report)),
        (f"Deflection of P under {_wrench_words(w)}\n"
         f"{'legs: ' + '-'.join(report['machine']['legs']) if report.get('machine') else 'bars: ' + report['bar_model']}; "
         f"{fe_text}, "
         f"stiffness ratio {num(report.get('fem_stiffness_ratio'), '.2g')}; cond(A) = {num(cond, '.3g')}",
         model_rows(report)),
    ]
    if _paper_columns(report):
        mismatch = report["reference_mismatch"]
        title = f"Against {_reference_word(report)} ({_paper_name(report)})"
        if mismatch:
            title += f"\nat another {mismatch}: not compared"
        sections.append((title, paper_rows(report)))
    spatial = len(quantities(report)) == 6
    stiffness_title = {6: "Stiffness at P (K mixes N/m, N/rad and N m/rad; its translational block K_xyz has eigenvalues in\n"
                          "N/m, its rotational block K_rr in N m/rad)",
                       3: "Stiffness at P (full K mixes N/m, N/rad and N m/rad; only its y-z block has eigenvalues in N/m)",
                       2: "Stiffness at P (a point platform: K is its y-z block, N/m)"}[len(quantities(report))]
    sections += [
        ("Joint forces (tension positive: leg k pulls the platform along its rod from the platform point to\n"
         "its universal joint)" if spatial else
         "Joint forces (tension positive: leg k pulls the platform along its bar or RPR actuator, a PPR leg\n"
         "along its slide's normal)"
         if report.get("machine") else
         "Joint forces (bars: axial, tension positive; F_Cy: chain 3 on the platform, +y)", force_rows(report)),
        ("Strain-energy shares", energy_rows(report)),
        (stiffness_title, stiffness_rows(report)),
    ]
    if report.get("modes"):
        sections += mode_sections(report["modes"])
    elif report.get("self_weight"):
        sections.append(weight_section(report["self_weight"]))
    if report.get("loaded"):  # --loaded: the stiffness under the case's wrench
        from compare.studies.loaded import loaded_sections

        sections += loaded_sections(report["loaded"], list(quantities(report)), matrix_rows)
    if report.get("indices"):
        from compare.studies import indices as stiffness_indices

        sections.append((f"Local stiffness indices (docs/reading-results.md)\n"
                         f"{stiffness_indices.spec_line(report['spec'])}", index_rows(report)))
    if report.get("compliance_ellipsoids"):
        from compare.studies.indices import ellipsoid_rows

        sections.append(("Compliance ellipsoids {C_xyz f : |f| = 1 N} (m/N) and {C_rr m : |m| = 1 N m} (rad/(N m)):\n"
                         "semi-axes and their unit directions in ground axes",
                         ellipsoid_rows(report["compliance_ellipsoids"])))
    return sections


def _wrench_words(w: dict[str, float]) -> str:
    """"fy = .. N, fz = .. N, mx = .. N m" of a report's wrench (every component it has)."""
    return ", ".join(f"{k} = {v:g} {'N' if k.startswith('f') else 'N m'}" for k, v in w.items())


def _matrices(report: dict[str, Any]) -> list[tuple[str, tuple[list[str], list[list[str]]]]]:
    out = []
    for name, m in report["models"].items():
        units = "(m/N, m/(N m); rad/N, rad/(N m))" if len(m["compliance"]) in (3, 6) else "(m/N)"
        out += [(f"C, {name} {units}", matrix_rows("C", m["compliance"])),
                (f"K = C^-1, {name}", matrix_rows("K", m["stiffness"]))]
    return out


def render_text(report: dict[str, Any]) -> str:
    """The human-readable report: the answer in its first lines, every line within 100 columns."""
    from compare.outputs.table import wrap_line

    head = report["case"] + (f"  ({report['file']})" if report.get("file") else "")
    out = (wrap_line(head, 100) if len(head) <= 100 or not report.get("file")
           else wrap_line(report["case"], 100) + wrap_line(f"  ({report['file']})", 100))
    out += [""] + wrap(report["summary"])
    for title, (header, rows) in _sections(report) + _matrices(report):
        out += ["", *(part for line in title.split("\n") for part in wrap_line(line, 100)), text_table(header, rows)]
    return "\n".join(out) + "\n"


def wrap(sentences: list[str], width: int = 100) -> list[str]:
    """Sentences wrapped to ``width`` columns, one paragraph."""
    import textwrap

    return textwrap.wrap(" ".join(sentences), width=width, break_on_hyphens=False)


def render_markdown(report: dict[str, Any]) -> str:
    """The report as GitHub-flavoured Markdown (for README files and issue threads)."""
    out = [f"## {md_escape(report['case'])}", "", md_escape(" ".join(report["summary"]))]
    for title, (header, rows) in _sections(report) + _matrices(report):
        out += ["", f"**{md_escape(title.replace(chr(10), '; '))}**", "", markdown_table(header, rows)]
    return "\n".join(out) + "\n"


def render_csv(report: dict[str, Any]) -> str:
    """Long-format CSV: one row per (model, quantity), SI units (dphi in rad)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["case", "model", "quantity", "value", "unit"])
    units = {"dx": "m", "dy": "m", "dz": "m", "dphi": "rad", "rx": "rad", "ry": "rad", "rz": "rad", "F_A": "N",
             "F_B": "N", "F_Cy": "N", **{f"F_{k}": "N" for k in range(1, 7)}}
    for name, m in report["models"].items():
        for q, v in zip(quantities(report), m["displacement"]):
            writer.writerow([report["case"], name, q, csv_number(v), units[q]])
        for q, v in m["joint_forces"].items():
            writer.writerow([report["case"], name, q, csv_number(v), units[q]])
        for q, v in m["energy_shares"].items():
            writer.writerow([report["case"], name, f"energy_share_{q}", csv_number(v), "1"])
    for name in report["models"]:  # the local stiffness indices (docs/reading-results.md)
        for q, entry in report.get("indices", {}).items():
            if q == "within_spec":
                writer.writerow([report["case"], name, "within_spec", int(entry[name]), "1"])
            else:
                writer.writerow([report["case"], name, q, csv_number(entry[name]), entry["unit"]])
    for name in ("analytic", "fem"):  # the natural frequencies, with --modes
        for k, f in enumerate(report.get("modes", {}).get(name, [])):
            writer.writerow([report["case"], name, f"f{k + 1}", csv_number(f), "Hz"])
    for column, values in reference_columns(report["reference"]).items():
        for q, v in values.items():
            writer.writerow([report["case"], f"{_reference_word(report).split()[-1]}_{column}", q, csv_number(v),
                             units[q]])
    return buffer.getvalue()
