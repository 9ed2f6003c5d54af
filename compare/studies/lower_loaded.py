"""``--loaded`` for a machine of lower mobility (3-PRS, Delta, Tricept): the stiffness about the state
the case's wrench loads, beside the linear one, from both models, with the buckling factors --
the JSON keys, text and verdict of the full-mobility ``loaded`` section
(:mod:`compare.studies.loaded`).

- analytic: :mod:`analytic.spatial.lower.loaded` and :mod:`~analytic.spatial.lower.loaded_delta`
  (the legs' Hessians at their platform points under the statics' forces, the bars', rods' and
  cranks' consistent geometric stiffness in as many beam-column segments as the FE's elements
  per bar, the rigid cross-bars' and the platform's lever arms);
- FE: the machine's frame (:mod:`compare.models.lower_frame`) under the wrench alone, solved to
  second order, its tangent at P with the rigid links' geometric term
  (:mod:`compare.models.lower_loaded_fem`); its second-order deflection beside the linear one
  (fem's space solver has no co-rotational solve: no nonlinear deflection, as for the
  full-mobility spatial machines);
- buckling: analytic, each compressed bar's Euler load (pinned at both ends, the smaller of its
  two bending planes, taper included; a Delta leg's first rod to go; the Tricept's tube carries no
  axial force); FE, the lowest linearized buckling factor of the whole frame.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.errors import CaseError
from compare.studies.loaded import TOLERANCE, _entry, _matrix, _number, _verdict, relative_change, relative_changes

NOTE = ("analytic: each compressed bar pinned at both ends, P_cr / |F| (null: in tension or no bar); FE: the lowest "
        "positive factor of the whole frame's linearized buckling (null: nothing compressed buckles)")


def machine_kind(case) -> tuple[str, Any]:
    """("3-PRS", "Delta" or "Tricept", the analytic machine) of a lower-mobility case (through
    :class:`compare.models.lower.LowerMobilityModel`)."""
    from analytic.spatial.lower import DeltaMachine, PRSMachine

    from compare.models.lower import LowerMobilityModel

    model = LowerMobilityModel(case).model
    return ("3-PRS" if isinstance(model, PRSMachine) else "Delta" if isinstance(model, DeltaMachine)
            else "Tricept"), model


def check_loaded(case, flag: str = "--loaded") -> None:
    """Refuse ``--loaded`` under a zero wrench (no load to be stiffer or softer under: its
    changes would read 0 % where they are 0 / 0) and where a rigid part makes a constrained
    direction infinitely stiff (a 3-PRS bar, a Tricept tube, a Delta's rods), naming its key path."""
    if not np.any(case.wrench):
        raise CaseError(f"wrench: {flag} gives the stiffness under the case's wrench, and this one is zero: "
                        "give the load (fx .. mz) the machine carries", "wrench")
    kind, model = machine_kind(case)
    if kind == "3-PRS":
        parts = [(f"machine.legs[{k}].bar", leg.bar, "a rigid bar holds its platform point rigidly along the "
                  "revolute axis") for k, leg in enumerate(model.legs)]
    elif kind == "Tricept":
        parts = [("machine.legs[3].tube", model.tube, "a rigid tube holds the platform rigidly in the central "
                  "leg's directions")]
    else:
        parts = [(f"machine.legs[{k}].parallelogram", leg.bars, "rigid rods close a rigid loop, which the FE's "
                  "loop closure carries without geometric stiffness") for k, leg in enumerate(model.legs)]
    for path, part, why in parts:
        if part is None:
            raise CaseError(f"{path}: {flag} needs the part's section ({why})", path)


def analytic_loaded(case, analysis) -> tuple[NDArray, NDArray]:
    """((k, 6, 6) K(F), (k, n_legs) the legs' axial forces, N, tension positive -- a Delta leg's
    its two rods' together) of the analytic model at the poses of ``analysis`` (a LowerAnalysis)
    under the case's wrench."""
    from analytic.spatial.lower.loaded import prs_loaded_stiffness, tricept_loaded_stiffness

    config = analysis.config
    kind, model = machine_kind(case)
    if kind == "3-PRS":
        out = prs_loaded_stiffness(config, case.wrench, case.fem.elements_per_bar)
    elif kind == "Delta":
        from analytic.spatial.lower.loaded_delta import delta_loaded_stiffness

        out = delta_loaded_stiffness(config, case.wrench, case.fem.elements_per_bar)
        out["axial"] = out["axial"][:, 0::2] + out["axial"][:, 1::2]  # each leg's pull: its two rods'
    else:
        from analytic.spatial.chains import leg_stiffness
        from analytic.spatial.lower.tricept import central_chain

        K_central = leg_stiffness(central_chain(config), config.legs.points["P"], model.size)
        out = tricept_loaded_stiffness(config, case.wrench, K_central)
    return out["stiffness"], out["axial"]


def bar_buckling(case, config, axial: NDArray) -> tuple[NDArray, NDArray]:
    """((k, n_legs) Euler loads, N, NaN without a bar; (k, n_legs) P_cr / -N, NaN in tension) --
    a Delta leg's the first of its two rods to buckle, under the rods' own forces."""
    from analytic.euler import euler_load, linear_law
    from analytic.spatial import loaded as spatial

    kind, model = machine_kind(case)

    def euler(bar, length):
        Iy, Iz, _ = bar.inertias()
        return min(euler_load(bar.E, linear_law(law.start, law.end), length, bar.count) for law in (Iy, Iz))

    if kind == "Tricept":
        loads = np.concatenate([spatial.bar_buckling_loads(config.legs), np.full((len(axial), 1), np.nan)], axis=1)
    elif kind == "Delta":
        from analytic.spatial.lower.loaded_delta import rod_tensions

        rods = rod_tensions(config, case.wrench)
        each = np.array([euler(bar, leg.rod_length) for leg in model.legs for bar in leg.bars])
        factors = spatial.buckling_factors(np.broadcast_to(each, rods.shape), rods).reshape(len(rods), 3, 2)
        first = np.argmin(np.where(np.isfinite(factors), factors, np.inf), axis=2)
        loads = np.take_along_axis(np.broadcast_to(each.reshape(3, 2), factors.shape), first[:, :, None], 2)[:, :, 0]
        return loads, np.take_along_axis(factors, first[:, :, None], 2)[:, :, 0]
    else:
        loads = np.broadcast_to(np.array([euler(leg.bar, leg.bar_length) for leg in model.legs]), axial.shape)
    return np.array(loads), spatial.buckling_factors(loads, axial)


def fem_joint_forces(case, frame, sol, config, index: int) -> NDArray:
    """(n_legs,) the legs' axial forces in the FE's loaded state (N, tension positive): the force
    each spherical joint passes to the platform along its bar or rod (a Delta leg: its two rods'
    together; the Tricept's tube: along its prismatic)."""
    kind, model = machine_kind(case)
    out = []
    for k in range(3):
        if kind == "Delta":
            A, M = config.points[f"leg{k}.platform"][index], config.points[f"leg{k}.proximal"][index]
            u = (A - M) / np.linalg.norm(A - M)
            out.append(sum(float(sol.constraint_force(f"leg {k + 1} rod {c} spherical joint")[:3] @ u) for c in "ab"))
            continue
        if kind == "3-PRS":
            A, S = config.points[f"leg{k}.platform"][index], config.points[f"leg{k}.slider"][index]
        else:
            A, S = config.legs.points[model.legs[k].platform_point][index], config.legs.points[f"leg{k}.joint"][index]
        u = (A - S) / np.linalg.norm(A - S)
        out.append(float(sol.constraint_force(f"leg {k + 1} spherical joint")[:3] @ u))
    if kind == "Tricept":
        P = config.legs.points["P"][index]
        w = (P - np.asarray(model.centre)) / np.linalg.norm(P - np.asarray(model.centre))
        out.append(float(sol.constraint_force("central prismatic")[:3] @ w))
    return np.array(out)


@dataclass
class LowerLoaded:
    """Both models' loaded state at k poses (module docstring)."""

    linear: dict[str, NDArray]
    loaded: dict[str, NDArray]
    forces: dict[str, NDArray]
    change: dict[str, NDArray]
    deflection: dict[str, NDArray]
    deflection_change: NDArray
    fem_vs_analytic: NDArray
    euler_loads: NDArray
    factors: NDArray
    fem_factor: NDArray
    notes: dict[int, str] = field(default_factory=dict)
    nonlinear_change = None  # fem's space solver has no co-rotational solve (loaded_figure reads it)
    fem_note = None

    @property
    def first_leg(self) -> NDArray:
        """(k,) the leg that buckles first, from 1 (0: none compressed)."""
        live = np.isfinite(self.factors)
        return np.where(live.any(axis=1), np.argmin(np.where(live, self.factors, np.inf), axis=1) + 1, 0)

    @property
    def factor(self) -> NDArray:
        return np.where(np.isfinite(self.factors).any(axis=1), np.nanmin(np.where(np.isfinite(self.factors),
                                                                                    self.factors, np.inf), axis=1),
                        np.nan)

    def ok(self, tolerance: float = TOLERANCE) -> NDArray:
        """(k,) 1.0 where every change is within ``tolerance`` and nothing buckles at the load, 0.0
        where one passes it, NaN where the FE gave no loaded state and the analytic change holds."""
        worst = np.fmax(np.fmax(self.change["analytic"], self.change["fem"]), self.deflection_change)
        out = np.where((worst > tolerance) | (self.factor <= 1.0) | (self.fem_factor <= 1.0), 0.0, 1.0)
        return np.where(np.isnan(self.change["fem"]) & (out == 1.0), np.nan, out)


def lower_loaded_state(case, analysis, fem, advance=None, buckling: bool = True, scale: float = 1.0) -> LowerLoaded:
    """Both models' loaded state at the poses of ``analysis`` (LowerAnalysis) and ``fem`` (its
    LowerFemAnalysis, linear, under the case's wrench) under ``scale`` times the case's wrench
    (the linear deflection scaled with it); ``advance`` called once per FE pose (a progress
    bar); ``buckling`` False: no FE buckling (NaN factors)."""
    from fem.errors import SolveError

    from compare.models.loaded_fem import condensed_at, frame_buckling_factor, tangent_solution
    from compare.models.lower_frame import build_lower_frame
    from compare.studies.loaded import deflection_changes

    check_loaded(case)
    linear = scale * np.asarray(fem.displacement, dtype=float)
    if scale != 1.0:
        from dataclasses import replace

        case = replace(case, wrench=scale * np.asarray(case.wrench, dtype=float))
    config, n = analysis.config, len(analysis.poses)
    model = machine_kind(case)[1]
    K_an, axial = analytic_loaded(case, analysis)
    loads, factors = bar_buckling(case, config, axial)
    K_fe, d2 = np.full((n, 6, 6), np.nan), np.full((n, 6), np.nan)
    f_fe, fem_factor, notes = np.full(axial.shape, np.nan), np.full(n, np.nan), {}
    elements = case.fem.elements_per_bar
    for i in range(n):  # one frame per pose
        frame = build_lower_frame(model, config, i, elements)
        loads_i = np.zeros(frame.model.n_dof)
        loads_i[6 * frame.platform: 6 * frame.platform + 6] = case.wrench
        try:
            sol = tangent_solution(frame.model, loads_i, True)
        except SolveError as exc:
            notes[i] = f"FE: {exc}"
        else:
            K_fe[i], d2[i] = condensed_at(sol, frame.platform, 6), sol.u[0, frame.platform]
            f_fe[i] = fem_joint_forces(case, frame, sol, config, i)
        if buckling:
            factor = frame_buckling_factor(build_lower_frame(model, config, i, elements).model,
                                           frame.platform, case.wrench)
            fem_factor[i] = np.nan if factor is None else factor
        if advance is not None:
            advance()
    K0 = {"analytic": analysis.stiffness, "fem": np.linalg.inv(fem.compliance)}
    K1 = {"analytic": K_an, "fem": K_fe}
    return LowerLoaded(K0, K1, {"analytic": axial, "fem": f_fe},
                       {m: relative_changes(K1[m], K0[m]) for m in K0},
                       {"linear": linear, "second_order": d2},
                       deflection_changes(d2, linear, float(model.size)),
                       relative_changes(K_fe, K_an), loads, factors, fem_factor, notes)


def pose_lower_loaded(result, tolerance: float = TOLERANCE) -> dict[str, Any]:
    """JSON ``loaded`` of a lower-mobility pose report (the keys of
    :func:`compare.studies.loaded.pose_loaded`)."""
    if result.fem is None:
        raise CaseError("--loaded: needs the FE model of the machine (compare/models/lower_frame.py)")
    s = lower_loaded_state(result.case, result.analytic, result.fem)
    out: dict[str, Any] = {"tolerance": tolerance, "models": {}, "notes": list(s.notes.values())}
    out["models"]["analytic"] = _entry(s.loaded["analytic"][0], s.linear["analytic"][0], s.forces["analytic"][0])
    if 0 in s.notes:
        out["models"]["fem"] = None
    else:
        entry = _entry(s.loaded["fem"][0], s.linear["fem"][0], s.forces["fem"][0])
        entry["deflection"] = {"linear": [float(v) for v in s.deflection["linear"][0]],
                               "second_order": [float(v) for v in s.deflection["second_order"][0]],
                               "relative_change": float(s.deflection_change[0])}
        out["models"]["fem"] = entry
        out["difference"] = {"stiffness": _matrix(s.loaded["fem"][0] - s.loaded["analytic"][0]),
                             "max_relative": relative_change(s.loaded["fem"][0], s.loaded["analytic"][0])}
    out["verdict"] = _verdict(out, tolerance)
    first = int(s.first_leg[0])
    out["buckling"] = {"analytic": {"euler_loads": [_number(v) for v in s.euler_loads[0]],
                                    "factors": [_number(v) for v in s.factors[0]],
                                    "first_leg": first or None, "factor": _number(s.factor[0]) if first else None},
                       "fem": {"factor": _number(s.fem_factor[0])}, "note": NOTE}
    return out


def loaded_text_blocks(loaded: dict[str, Any]) -> list:
    """The ``loaded`` section as blocks of :func:`compare.outputs.table.render_blocks_text`."""
    from compare.casefiles.axes import DEFLECTION_NAMES, WRENCH_NAMES
    from compare.outputs.table import num
    from compare.studies.loaded import loaded_sections

    def matrix_rows(name, M):
        return (["", *DEFLECTION_NAMES[6]],
                [[q] + [num(v, ".4e") for v in row] for q, row in zip(WRENCH_NAMES[6], M)])

    return [("table", title, header, rows)
            for title, (header, rows) in loaded_sections(loaded, list(DEFLECTION_NAMES[6]), matrix_rows)]


def with_loaded_text(reports):
    """The pose report's renderers (:mod:`compare.studies.lower_report`'s render_text,
    render_markdown, render_csv) with the ``loaded`` section appended to the text and Markdown."""
    from types import SimpleNamespace

    from compare.outputs.table import render_blocks_markdown, render_blocks_text

    def text(report):
        return (reports.render_text(report).rstrip("\n") + "\n\n"
                + render_blocks_text(loaded_text_blocks(report["loaded"])))

    def markdown(report):
        return (reports.render_markdown(report).rstrip("\n") + "\n\n"
                + render_blocks_markdown(loaded_text_blocks(report["loaded"]), "Stiffness under the case's wrench"))

    return SimpleNamespace(render_text=text, render_markdown=markdown, render_csv=reports.render_csv,
                           FE_MISSING=reports.FE_MISSING)
