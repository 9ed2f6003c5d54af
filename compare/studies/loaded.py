"""The pose report's loaded-mode stiffness (``--loaded``): the stiffness about the state the
case's wrench loads, beside the linear one, from both models.

- analytic: K(F) = A diag(1/d) A^T plus the geometric term of the legs' forces F = A^-1 W (their
  directions and lever arms turning under them; :mod:`analytic.planar.loaded`,
  :mod:`analytic.spatial.loaded`: the conservative congruence transformation of Chen & Kao 2000,
  first order in the load);
- FE: the machine's frame under the wrench alone, solved to second order (K + K_G(N) with N the
  converged axial forces, fem's P-Delta), its tangent condensed at P with the rigid links'
  geometric term (:mod:`compare.models.loaded_fem`); and its second-order deflection beside the
  linear one.

The relative change of a stiffness K_L from the linear K_0 is measured without units: the
largest |lambda| of (K_L - K_0) x = lambda K_0 x, i.e. the largest relative change of the
stiffness along any deflection (the strain energy of a deflection x changes by at most that
fraction).  A change above the tolerance (:data:`TOLERANCE`, 1 %) gets a verdict: the linear
answer is off by more than that at this load.
"""
from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from compare.casefiles.axes import ROTATIONS

TOLERANCE = 0.01
"""The relative change of the stiffness (or of the FE deflection) above which the report says the
linear answer is off at the case's load."""


def relative_change(K_loaded: NDArray, K_linear: NDArray) -> float:
    """The largest |lambda| of (K_L - K_0) x = lambda K_0 x (K_0 symmetric positive definite; the
    symmetric part of K_L): the largest relative change of the stiffness along any deflection."""
    return float(relative_changes(np.asarray(K_loaded)[None], np.asarray(K_linear)[None])[0])


def relative_changes(K_loaded: NDArray, K_linear: NDArray) -> NDArray[np.float64]:
    """(n,) :func:`relative_change` at each of n poses (K_L, K_0 (n, d, d); symmetric parts): with
    S = diag(K_0)^-1/2 (the problem's eigenvalues do not change under S . S) and S K_0 S =
    V diag(w) V^T, the largest |eigenvalue| of W^-1/2 V^T S (K_L - K_0) S V W^-1/2.  NaN where
    either matrix holds a NaN or K_0 is not positive definite (a loaded K beyond buckling)."""
    K_loaded, K_linear = np.asarray(K_loaded, dtype=float), np.asarray(K_linear, dtype=float)
    out = np.full(len(K_linear), np.nan)
    diagonal = np.diagonal(K_linear, axis1=1, axis2=2)
    ok = (np.all(np.isfinite(K_loaded), axis=(1, 2)) & np.all(np.isfinite(K_linear), axis=(1, 2))
          & np.all(diagonal > 0, axis=1))
    if not ok.any():
        return out
    s = 1.0 / np.sqrt(diagonal[ok])
    scale = s[:, :, None] * s[:, None, :]
    K0 = 0.5 * (K_linear[ok] + np.swapaxes(K_linear[ok], 1, 2)) * scale
    D = 0.5 * (K_loaded[ok] + np.swapaxes(K_loaded[ok], 1, 2)) * scale - K0
    w, V = np.linalg.eigh(K0)
    positive = w[:, 0] > 1e-14 * w[:, -1]
    root = V / np.sqrt(np.where(w > 0, w, np.nan))[:, None, :]  # V W^-1/2
    M = np.swapaxes(root, 1, 2) @ D @ root
    values = np.max(np.abs(np.linalg.eigvalsh(np.where(positive[:, None, None], M, 0.0))), axis=1)
    out[np.flatnonzero(ok)] = np.where(positive, values, np.nan)
    return out


def fem_function(machine):
    """The FE loaded-state function of a planar or spatial machine description
    (:mod:`compare.models.loaded_fem`)."""
    from compare.models import loaded_fem

    return loaded_fem.loaded_spatial_fem_stiffness if machine.n_dof == 6 else loaded_fem.loaded_fem_stiffness


def _generic(result):
    """(machine description, its analysis at the pose, loaded-model module, FE function) of a
    case (:func:`compare.models.loaded_fem.generic_description`)."""
    from compare.models import loaded_fem

    machine, an = loaded_fem.generic_description(result.case, result.analytic)
    return machine, an, loaded_model(machine), fem_function(machine)


def loaded_model(machine):
    """The analytic loaded-mode module of a planar or spatial machine description
    (:mod:`analytic.planar.loaded`, :mod:`analytic.spatial.loaded`)."""
    if machine.n_dof == 6:
        from analytic.spatial import loaded as model
    else:
        from analytic.planar import loaded as model
    return model


def _matrix(K: NDArray) -> list[list[float]]:
    return [[float(v) for v in row] for row in K]


def pose_loaded(result, tolerance: float = TOLERANCE) -> dict[str, Any]:
    """JSON ``loaded`` of a pose report (the module docstring)."""
    from fem.errors import SolveError

    case = result.case
    machine, an, model, fem_of = _generic(result)
    K0 = {"analytic": np.asarray(result.analytic.stiffness[0], dtype=float),
          "fem": np.asarray(result.fem.stiffness[0], dtype=float)}
    K_an = model.loaded_stiffness(an.config.take(slice(0, 1)), an.joint_forces[:1])[0]
    out: dict[str, Any] = {"tolerance": tolerance, "models": {}, "notes": []}
    out["models"]["analytic"] = _entry(K_an, K0["analytic"], an.joint_forces[0])
    try:
        fe = fem_of(machine, an.config.take(slice(0, 1)), case.wrench, case.fem, second_order=True)
    except SolveError as exc:
        out["models"]["fem"] = None
        out["notes"].append(f"FE: {exc}")
    else:
        entry = _entry(fe["stiffness"][0], K0["fem"], fe["joint_forces"][0])
        linear = np.asarray(result.fem.displacement[0], dtype=float)
        second = fe["displacement"][0]
        entry["deflection"] = {"linear": [float(v) for v in linear], "second_order": [float(v) for v in second],
                               "relative_change": _deflection_change(second, linear, machine)}
        nonlinear = _nonlinear(machine, an.config.take(slice(0, 1)), case, linear)
        if nonlinear["nonlinear_status"] == "unsupported":    # a spatial frame's joint: the second order stays
            out["notes"].append(f"FE: the deflection's verdict is the second-order solve's: the co-rotational "
                                f"solve does not model this frame ({nonlinear['nonlinear_message']})")
        else:
            entry["deflection"].update(nonlinear)
        out["models"]["fem"] = entry
        out["difference"] = {"stiffness": _matrix(fe["stiffness"][0] - K_an),
                             "max_relative": relative_change(fe["stiffness"][0], K_an)}
    out["verdict"] = _verdict(out, tolerance)
    out["buckling"] = _buckling(machine, an, model, case)
    return out


def _nonlinear(machine, config, case, linear: NDArray) -> dict[str, Any]:
    """JSON keys of ``loaded.models.fem.deflection`` from the FE's co-rotational solve of a
    machine's frame, planar or spatial (:func:`compare.models.loaded_fem.nonlinear_fem_deflection`;
    a spatial frame with a joint that solve does not model: status "unsupported", and the caller
    keeps the second-order deflection as the verdict's):
    ``nonlinear`` P's deflection (null where the solve did not reach the full load),
    ``nonlinear_status`` fem's status, ``nonlinear_message``, ``nonlinear_load_factor`` the load
    factor reached, ``nonlinear_relative_change`` its change from the linear one (null: none)."""
    from compare.models.loaded_fem import nonlinear_fem_deflection

    nl = nonlinear_fem_deflection(machine, config, case.wrench, case.fem)
    d, status = nl["displacement"][0], nl["status"][0]
    converged = status == "converged"
    return {"nonlinear": [float(v) for v in d] if converged else None, "nonlinear_status": status,
            "nonlinear_message": nl["message"][0], "nonlinear_load_factor": _number(nl["load_factor"][0]),
            "nonlinear_relative_change": _deflection_change(d, linear, machine) if converged else None}


def _buckling(machine, an, model, case) -> dict[str, Any]:
    """JSON ``loaded.buckling``: each compressed bar's Euler load factor (analytic, taper
    included) and the leg that goes first; the whole frame's lowest linearized buckling factor
    (FE)."""
    from compare.models.loaded_fem import machine_buckling_factor

    config = an.config.take(slice(0, 1))
    loads, factors, first, factor = bar_factors(machine, config, an.joint_forces[:1], model)
    fe = machine_buckling_factor(machine, config, case.wrench, case.fem)
    return {"analytic": {"euler_loads": [_number(v) for v in loads[0]], "factors": [_number(v) for v in factors[0]],
                         "first_leg": None if first[0] < 0 else int(first[0]) + 1,
                         "factor": None if first[0] < 0 else float(factor[0])},
            "fem": {"factor": fe},
            "note": "analytic: each compressed bar pinned at both ends, P_cr / |F| (null: in tension or no bar); "
                    "FE: the lowest positive factor of the whole frame's linearized buckling (null: nothing "
                    "compressed buckles)"}


def bar_factors(machine, config, forces: NDArray, model) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Each bar's Euler buckling at the n poses of ``config`` under the leg forces ``forces``
    (n, n_legs), N: (Euler loads (n, n_legs) N, load factors P_cr / -F (n, n_legs; NaN in tension
    or no bar), the leg that goes first (n,) from 0 (-1: none compressed), its factor (n,) NaN
    where none).  ``model``: :mod:`analytic.planar.loaded` or :mod:`analytic.spatial.loaded`."""
    F = np.asarray(forces, dtype=float)
    loads = np.broadcast_to(model.bar_buckling_loads(config if machine.n_dof == 6 else machine), F.shape)
    factors = model.buckling_factors(loads, F)
    live = np.isfinite(factors)
    first = np.where(live.any(axis=1), np.argmin(np.where(live, factors, np.inf), axis=1), -1)
    factor = np.where(first >= 0, np.take_along_axis(factors, np.maximum(first, 0)[:, None], axis=1)[:, 0], np.nan)
    return np.asarray(loads), factors, first, factor


def _number(v) -> float | None:
    return float(v) if np.isfinite(v) else None


def _deflection_change(second: NDArray, linear: NDArray, machine) -> float:
    """max |second - linear| over max |linear|, rotations as lengths (times the machine's size)."""
    return float(deflection_changes(np.asarray(second)[None], np.asarray(linear)[None], machine_size(machine))[0])


def deflection_changes(second: NDArray, linear: NDArray, size: float) -> NDArray[np.float64]:
    """(n,) max |second - linear| over max |linear| per pose, rotations as lengths (times the
    machine's ``size``, m); ``second``, ``linear`` (n, n_dof)."""
    second, linear = np.asarray(second, dtype=float), np.asarray(linear, dtype=float)
    scale = np.ones(linear.shape[1])
    scale[list(ROTATIONS[linear.shape[1]])] = size
    a, b = second * scale, linear * scale
    return np.max(np.abs(a - b), axis=1) / np.maximum(np.max(np.abs(b), axis=1), np.finfo(float).tiny)


def machine_size(machine) -> float:
    """The machine's size (m) that turns its rotations into lengths."""
    if machine.n_dof == 6:
        from analytic.spatial.model import platform_size

        return platform_size(machine)
    from analytic.geometry import characteristic_length

    return characteristic_length(machine)


def _entry(K: NDArray, K0: NDArray, forces: NDArray) -> dict[str, Any]:
    return {"stiffness": _matrix(K), "compliance": _matrix(np.linalg.inv(K)),
            "stiffness_change": _matrix(K - K0), "relative_change": relative_change(K, K0),
            "joint_forces": [float(v) for v in forces]}


def _verdict(out: dict[str, Any], tolerance: float) -> str:
    changes = {name: m["relative_change"] for name, m in out["models"].items() if m is not None}
    worst = max(changes.values())
    fe = out["models"].get("fem")
    words = ", ".join(f"{name} {100 * v:.3g} %" for name, v in changes.items())
    if fe is None:
        return (f"the FE's second-order solve refused this load ({out['notes'][-1]}); the analytic loaded "
                f"stiffness changes by {100 * changes['analytic']:.3g} %")
    d = fe["deflection"]
    solve, deflection = "second-order", d["relative_change"]
    if "nonlinear_status" in d:  # the verdict is the co-rotational solve's
        if d["nonlinear"] is None:
            return (f"the linear answer is off at this load: the FE's nonlinear (co-rotational) solve did not "
                    f"reach the case's load ({d['nonlinear_status']}: {d['nonlinear_message']}); the loaded "
                    f"stiffness differs from the linear one by up to {100 * worst:.3g} % ({words})")
        solve, deflection = "nonlinear (co-rotational)", d["nonlinear_relative_change"]
    if worst > tolerance or deflection > tolerance:
        return (f"the linear answer is off at this load: the loaded stiffness differs from the linear one by "
                f"up to {100 * worst:.3g} % ({words}), the FE's {solve} deflection from its linear one by "
                f"{100 * deflection:.3g} % (tolerance {100 * tolerance:g} %)")
    return (f"the linear answer holds at this load: the loaded stiffness differs from the linear one by at most "
            f"{100 * worst:.3g} % ({words}), the FE's {solve} deflection from its linear one by "
            f"{100 * deflection:.3g} % (tolerance {100 * tolerance:g} %)")


def loaded_sections(loaded: dict[str, Any], quantities: list[str], matrix_rows) -> list:
    """Report sections (title, (header, rows)) of ``loaded`` for the text and Markdown reports
    (``matrix_rows``: the report's table of a matrix)."""
    from compare.outputs.table import num

    models = {name: m for name, m in loaded["models"].items() if m is not None}
    title = ("Stiffness under the case's wrench (loaded mode: K + the geometric term of the legs' forces; "
             "--loaded)\n" + loaded["verdict"])
    rows = [[name, num(m["relative_change"] * 100, ".4g"), " ".join(num(v, "+.4g") for v in m["joint_forces"])]
            for name, m in models.items()]
    out = [(title, (["model", "change of K (%)", "leg forces at the loaded state (N)"], rows))]
    fe = models.get("fem")
    if fe is not None:
        d = fe["deflection"]
        rows = [["linear", *(num(v, "+.6e") for v in d["linear"])],
                ["second order", *(num(v, "+.6e") for v in d["second_order"])]]
        title = "FE deflection at P, linear and second order (m, rad)"
        if "nonlinear_status" in d:
            title = "FE deflection at P, linear, second order and nonlinear (co-rotational) (m, rad)"
            rows.append(["nonlinear (co-rotational)", *(num(v, "+.6e") for v in d["nonlinear"])] if d["nonlinear"]
                        else ["nonlinear (co-rotational)", f"{d['nonlinear_status']}: {d['nonlinear_message']}",
                              *["-"] * (len(quantities) - 1)])
        out.append((title, (["solve", *quantities], rows)))
    b = loaded.get("buckling")
    if b is not None:
        a = b["analytic"]
        first = "none compressed" if a["first_leg"] is None else f"leg {a['first_leg']} goes first"
        rows = [[f"leg {k + 1}", num(P, ".6g") if P is not None else "-", num(f, ".6g") if f is not None else "-"]
                for k, (P, f) in enumerate(zip(a["euler_loads"], a["factors"]))]
        fe = b["fem"]["factor"]
        rows.append(["FE frame", "-", num(fe, ".6g") if fe is not None else "-"])
        out.append((f"Buckling under the case's wrench: load factors (analytic: {first}; FE: the whole frame)",
                    (["part", "Euler load (N)", "load factor"], rows)))
    for name, m in models.items():
        out.append((f"K loaded, {name}", matrix_rows("K", m["stiffness"])))
    return out
