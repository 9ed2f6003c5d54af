"""Workspace maps: a (y, z) grid at a fixed phi -- reachability, conditioning, deflection,
stiffness eigenvalues and FE-analytic discrepancy, as a table, a summary and heatmaps."""
from __future__ import annotations

import csv
import io
from typing import Any

import numpy as np

from .difference import characteristic_length, study_differences
from .figures import pyplot, save
from .sweep import SweepResult
from .table import csv_number, num, render_blocks_markdown, render_blocks_text


def grid_fields(result: SweepResult) -> dict[str, np.ndarray]:
    """Per-point fields, each (n,) with NaN where the pose is invalid."""
    d = result.full(result.analytic.displacement)
    K = result.analytic.stiffness
    eig = result.full(np.linalg.eigvalsh(0.5 * (K[:, :2, :2] + np.swapaxes(K[:, :2, :2], 1, 2)))
                      if len(K) else np.zeros((0, 2)))
    fields = {
        "reachable": np.isfinite(result.condition).astype(float),
        "cond_A": result.condition,
        "deflection_m": np.hypot(d[:, 0], d[:, 1]),
        "dphi_rad": d[:, 2],
        "k_min_N_per_m": eig[:, 0],
        "k_max_N_per_m": eig[:, 1],
    }
    if result.fem is not None:
        rel = study_differences(result.analytic, result.fem, characteristic_length(result.case.params))
        fields["fem_vs_analytic"] = result.full(rel["worst"])
    return fields


def summary(result: SweepResult) -> dict[str, Any]:
    case, study = result.case, result.case.study
    fields = grid_fields(result)
    near = np.isfinite(result.condition) & (result.condition > study.near_singular_condition)

    def where(name: str, pick) -> dict[str, Any] | None:
        values = fields[name]
        if not np.any(np.isfinite(values)):
            return None
        i = int(pick(np.where(np.isfinite(values), values, np.nan)))
        return {"value": float(values[i]), "y": float(result.poses[i, 0]), "z": float(result.poses[i, 1])}

    out = {
        "case": case.name,
        "file": str(case.path) if case.path else None,
        "study": "workspace",
        "description": study.description,
        "wrench": dict(zip(("fy", "fz", "mx"), map(float, case.wrench))),
        "grid": {"y": study.grid[0].tolist(), "z": study.grid[1].tolist(), "phi": float(result.poses[0, 2])},
        "points": int(len(result.poses)),
        "reachable": int(np.isfinite(result.condition).sum()),
        "singular": int((np.isfinite(result.condition) & ~result.valid).sum()),
        "near_singular": int(near.sum()),
        "near_singular_condition": study.near_singular_condition,
        "valid": int(result.valid.sum()),
        "largest_deflection": where("deflection_m", np.nanargmax),
        "smallest_stiffness_eigenvalue": where("k_min_N_per_m", np.nanargmin),
        "largest_condition": where("cond_A", np.nanargmax),
    }
    if "fem_vs_analytic" in fields:
        out["max_difference_relative"] = where("fem_vs_analytic", np.nanargmax)
    return out


def blocks(s: dict[str, Any]) -> list:
    """The workspace summary as text and table blocks (compare.table): the answer first."""
    head = [s["case"] + (f"  ({s['file']})" if s.get("file") else "")]
    diff = s.get("max_difference_relative")
    counts = (f"{s['valid']} of {s['points']} points valid ({s['reachable']} reachable, {s['singular']} singular, "
              f"{s['near_singular']} near-singular with cond(A) > {s['near_singular_condition']:g})")
    if diff:
        head.append(f"FE = analytic to {num(diff['value'], '.1e')} over the map (largest relative difference over "
                    f"dy, dz, dphi, the joint forces, C and K); {counts}.")
    else:
        head.append(counts + ".")
    rows = []
    labels = {"largest_deflection": "largest |(dy, dz)| (m)",
              "smallest_stiffness_eigenvalue": "smallest eigenvalue of K_yz (N/m)",
              "largest_condition": "largest cond(A)", "max_difference_relative": "largest FE - analytic (relative)"}
    for key, label in labels.items():
        item = s.get(key)
        if item:
            rows.append([label, num(item["value"], ".4e"), num(item["y"], ".4g"), num(item["z"], ".4g")])
    return [("text", head), ("text", [f"workspace: {s['description']}"]),
            ("table", "", ["quantity", "value", "at y (m)", "at z (m)"], rows)]


def render_text(s: dict[str, Any]) -> str:
    return render_blocks_text(blocks(s))


def render_markdown(s: dict[str, Any]) -> str:
    return render_blocks_markdown(blocks(s), s["case"])


def points_csv(result: SweepResult) -> str:
    fields = grid_fields(result)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["index", "y_m", "z_m", "phi_rad", "status", *fields])
    for i, pose in enumerate(result.poses):
        writer.writerow([i, *map(csv_number, pose), "ok" if result.valid[i] else result.reasons[i],
                         *(csv_number(v[i]) for v in fields.values())])
    return buffer.getvalue()


def plot_maps(path, result: SweepResult, fmt: str):
    """Heatmaps of the workspace fields with the reachable boundary and the near-singular region."""
    plt = pyplot()

    study = result.case.study
    y, z = study.grid
    shape = (len(y), len(z))
    fields = grid_fields(result)
    panels = [
        ("cond_A", "log10 cond(A)", np.log10),
        ("deflection_m", "log10 |(dy, dz)| under W (m)", np.log10),
        ("dphi_rad", "log10 |dphi| under W (deg)", lambda v: np.log10(np.abs(np.degrees(v)))),
        ("k_min_N_per_m", "smallest eigenvalue of K_yz (N/m)", None),
        ("k_max_N_per_m", "largest eigenvalue of K_yz (N/m)", None),
    ]
    if "fem_vs_analytic" in fields:
        panels.append(("fem_vs_analytic", "log10 |FE - analytic| / |analytic|",
                       lambda v: np.log10(np.maximum(v, 1e-17))))
    fig, axes = plt.subplots(2, 3, figsize=(14, 9), dpi=110)
    reachable = fields["reachable"].reshape(shape)
    near = (np.nan_to_num(fields["cond_A"], nan=0.0) > study.near_singular_condition).reshape(shape)
    for ax, (key, title, transform) in zip(axes.ravel(), panels):
        values = fields[key].reshape(shape)
        if transform is not None:
            with np.errstate(invalid="ignore", divide="ignore"):
                values = transform(values)
        mesh = ax.pcolormesh(y, z, values.T, shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, shrink=0.85)
        if 0 < reachable.sum() < reachable.size:
            ax.contour(y, z, reachable.T, levels=[0.5], colors="k", linewidths=1.5)
        if near.any():
            ax.contourf(y, z, near.T.astype(float), levels=[0.5, 1.5], colors="none", hatches=["///"])
            ax.contour(y, z, near.T.astype(float), levels=[0.5], colors="red", linewidths=1)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("y (m)")
        ax.set_ylabel("z (m)")
        ax.set_aspect("equal")
    for ax in axes.ravel()[len(panels):]:
        ax.axis("off")
    W = result.case.wrench
    fig.suptitle(f"{result.case.name}: {study.description}; W = ({W[0]:g} N, {W[1]:g} N, {W[2]:g} N m)\n"
                 f"black: reachable boundary; red hatched: near-singular, cond(A) > {study.near_singular_condition:g}; "
                 "blank: unreachable", fontsize=10)
    fig.tight_layout()
    return save(fig, path, fmt)
