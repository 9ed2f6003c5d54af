"""VTK export through meshio, for ParaView.

Points are 3D with x = 0 and the model's (y, z) as VTK (y, z), so the machine lies in the VTK
y-z plane.  Point data: ``displacement`` (3 components, x = 0) for Warp By Vector, and
``rotation`` (theta_x, rad).  Every cell carries ``kind`` (0 beam, 1 spring, 2 spring to ground,
3 constraint, 4 support), ``id`` (index of the beam, spring or constraint in the model), ``N``,
``V``, ``M`` (N, N, N m, the section forces of beams; see fem.elements for the signs),
``spring_force`` (N or N m, the force of springs), ``sigma_max`` (Pa), ``energy`` (J) and
``release`` (beams: 0 none, 1 a hinge at end i, 2 at end j, 3 both).  A force a cell does not
carry is 0 (a spring has no M), and ``kind`` tells the cells apart.  ``sigma_max`` needs the
section's fibre distance ``c``: it is written only when some section gives one, and is NaN on the
beams whose section does not and on every other cell -- a stress that is not known is never 0.  Use
Threshold on ``kind`` to show one block.  Beams are drawn with ``points_per_element`` + 1
points from the cubic Hermite functions, so the warped shape is curved as the element deforms.

Field data (``field_data`` of :func:`write_vtu`: text, numbers or short vectors) is written
into the file's ``<FieldData>`` -- meshio 5.3 drops it from a .vtu, so it is inserted after.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

import numpy as np

from .elements import hermite_displacements, section_forces
from .files import atomic_path


def quoteattr(text: str) -> str:
    """``text`` as a double-quoted XML attribute value (xml.sax.saxutils.quoteattr without its
    import of urllib and http: 25 ms)."""
    escaped = (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")
               .replace("\n", "&#10;").replace("\r", "&#13;").replace("\t", "&#9;"))
    return f'"{escaped}"'


KIND = {"beam": 0, "spring": 1, "ground_spring": 2, "constraint": 3, "support": 4}
CELL_FIELDS = ("kind", "id", "N", "V", "M", "spring_force", "sigma_max", "energy", "release")


def to_mesh(solution, case: int = 0, points_per_element: int = 8):
    """A :class:`meshio.Mesh` of one load case of a :class:`fem.Solution`."""
    import meshio

    model = solution.model
    beams = solution.beams
    nodes = np.asarray(model.nodes, dtype=float).reshape(-1, 2)
    u = solution.u[case]
    n_nodes, m = len(nodes), len(beams.L)
    k = max(int(points_per_element), 1)
    t = np.linspace(0.0, 1.0, k + 1)

    # beam sub-points: undeformed positions and Hermite displacements
    if hasattr(solution, "element_local_displacements"):  # a released end drawn with its own rotation
        u_local = solution.element_local_displacements[case]
    else:
        u_local = np.einsum("mab,mb->ma", beams.R, solution.element_displacements[case])
    local_disp, theta = hermite_displacements(u_local, beams.L, t)
    c, s = beams.direction[:, 0, None], beams.direction[:, 1, None]
    disp_y = c * local_disp[..., 0] - s * local_disp[..., 1]
    disp_z = s * local_disp[..., 0] + c * local_disp[..., 1]
    start = nodes[beams.connectivity[:, 0]]
    pos = start[:, None, :] + (beams.L[:, None] * t)[..., None] * beams.direction[:, None, :]

    points_yz = np.vstack([nodes, pos.reshape(-1, 2)])
    disp_yz = np.vstack([u[:, :2], np.stack([disp_y, disp_z], axis=-1).reshape(-1, 2)])
    rotation = np.concatenate([u[:, 2], theta.reshape(-1)])
    zeros = np.zeros((len(points_yz), 1))
    points = np.hstack([zeros, points_yz])
    displacement = np.hstack([zeros, disp_yz])

    blocks, data = [], {f: [] for f in CELL_FIELDS}

    def add_block(cell_type, cells, **fields):
        blocks.append((cell_type, np.asarray(cells, dtype=int)))
        n = len(cells)
        for f in CELL_FIELDS:
            default = np.nan if f == "sigma_max" else 0.0  # unknown, not zero
            data[f].append(np.broadcast_to(np.asarray(fields.get(f, default), dtype=float), (n,)).copy())

    if m:
        base = n_nodes + np.arange(m)[:, None] * (k + 1)
        cells = np.stack([base + np.arange(k), base + np.arange(1, k + 1)], axis=-1).reshape(-1, 2)
        mid = beams.L[:, None] * (t[:-1] + t[1:]) / 2
        if hasattr(solution, "section_forces_at"):
            N, V, M = (f[case] for f in solution.section_forces_at(mid))
        else:
            N, V, M = section_forces(solution.end_forces[case], beams.L, mid)
        rep = lambda a: np.repeat(a, k)  # noqa: E731 - per element -> per segment
        released = beams.released if getattr(beams, "released", None) is not None else np.zeros(m)
        add_block("line", cells, kind=KIND["beam"], id=rep(np.arange(m)), N=N.ravel(), V=V.ravel(), M=M.ravel(),
                  sigma_max=rep(solution.sigma_max()[case]) if hasattr(solution, "sigma_max") else np.nan,
                  energy=rep(solution.beam_energy[case]), release=rep(released))
    if model.springs:
        conn = np.array([(i, j) for i, j, _, _ in model.springs])
        force, energy = solution.spring_forces[case], solution.spring_energy[case]
        two = conn[:, 1] >= 0
        if np.any(two):
            add_block("line", conn[two], kind=KIND["spring"], id=np.flatnonzero(two), spring_force=force[two],
                      energy=energy[two])
        if np.any(~two):
            add_block("vertex", conn[~two, :1], kind=KIND["ground_spring"], id=np.flatnonzero(~two),
                      spring_force=force[~two], energy=energy[~two])
    links = [(c.nodes[0], c.nodes[-1], index) for index, c in enumerate(model.constraints) if len(c.nodes) >= 2]
    if links:
        arr = np.array(links)
        add_block("line", arr[:, :2], kind=KIND["constraint"], id=arr[:, 2], energy=0.0)
    supports = [(c.nodes[0], index) for index, c in enumerate(model.constraints) if len(c.nodes) == 1]
    if supports:
        arr = np.array(supports)
        add_block("vertex", arr[:, :1], kind=KIND["support"], id=arr[:, 1], energy=0.0)
    if not any(section.c is not None for section in model.sections):
        del data["sigma_max"]  # no fibre distance anywhere: the quantity is not known at all
    return meshio.Mesh(points, blocks, point_data={"displacement": displacement, "rotation": rotation},
                       cell_data=data)


def write_vtu(path: str | Path, solution, case: int = 0, points_per_element: int = 8,
              field_data: dict | None = None) -> Path:
    """Write one load case as a .vtu file (atomically); returns the path.

    ``field_data``: name -> text, number or short sequence of numbers, written as the file's
    FieldData (:func:`write_mesh`; ParaView shows it in the Information panel).
    """
    return write_mesh(path, to_mesh(solution, case, points_per_element), field_data)


def write_mesh(path: str | Path, mesh, field_data: dict | None = None) -> Path:
    """Write a :class:`meshio.Mesh` as a .vtu file (atomically) with ``field_data`` in its
    ``<FieldData>`` (:func:`field_data_xml`; meshio 5.3 drops field data from a .vtu, so it is
    inserted into the XML after).  Every VTK file of the tool goes through here."""
    import meshio

    path = Path(path)
    with atomic_path(path) as tmp:
        meshio.write(tmp, mesh, file_format="vtu")
        if field_data:
            text = tmp.read_text(encoding="utf-8")
            tmp.write_text(text.replace("<UnstructuredGrid>", "<UnstructuredGrid>\n" + field_data_xml(field_data), 1),
                           encoding="utf-8")
    return path


TEXT_SEPARATOR = " = "
"""How text was written before: an array named ``name = text``; :func:`read_field_data` still
reads it."""
TEXT_TYPE = "UInt8"
"""A text value is an array of this type holding its UTF-8 bytes (numbers are Float64 or Int64):
meshio reads it (it cannot read VTK String arrays), :func:`field_text` turns it back into text."""


def field_data_xml(fields: dict) -> str:
    """A VTK XML ``<FieldData>`` block: numbers as Float64 (Int64 for integers) arrays of one
    tuple; text as a UInt8 array of its UTF-8 bytes (one tuple per byte), named by its key.
    A number that is not finite (a value not known) is left out."""
    lines = ["<FieldData>"]
    for name, value in fields.items():
        if isinstance(value, str):
            data = value.encode("utf-8")
            lines.append(f'<DataArray type="{TEXT_TYPE}" Name={quoteattr(name)} NumberOfTuples="{len(data)}" '
                         f'NumberOfComponents="1" format="ascii">{" ".join(str(b) for b in data)}</DataArray>')
            continue
        values = np.atleast_1d(np.asarray(value))
        if not np.issubdtype(values.dtype, np.number):
            raise ValueError(f"field data {name!r}: text, a number or numbers, got {str(value)[:60]}")
        if not np.all(np.isfinite(values)):
            continue  # a value that is not known is left out, never written as a number
        kind = "Int64" if np.issubdtype(values.dtype, np.integer) else "Float64"
        text = " ".join(repr(int(v)) if kind == "Int64" else repr(float(v)) for v in values)
        lines.append(f'<DataArray type="{kind}" Name={quoteattr(name)} NumberOfTuples="1" '
                     f'NumberOfComponents="{len(values)}" format="ascii">{text}</DataArray>')
    lines.append("</FieldData>")
    return "\n".join(lines) + "\n"


def field_text(values) -> str:
    """The text of a field-data array written by :func:`field_data_xml` (e.g. as meshio reads
    it, ``mesh.field_data[name]``)."""
    return bytes(np.asarray(values).astype(np.uint8).ravel().tolist()).decode("utf-8")


def read_field_data(path: str | Path) -> dict:
    """The FieldData of a .vtu written by :func:`write_vtu`, read back from the XML (a check that
    it is really in the file): name -> text or list of numbers."""
    import xml.etree.ElementTree as ET

    out = {}
    grid = ET.parse(path).getroot().find("UnstructuredGrid")
    block = grid.find("FieldData") if grid is not None else None
    for array in (block if block is not None else []):
        name = array.get("Name")
        words = (array.text or "").split()
        if array.get("type") == TEXT_TYPE:
            out[name] = field_text([int(w) for w in words])
        elif TEXT_SEPARATOR in name:  # the former packing of text into the name
            key, text = name.split(TEXT_SEPARATOR, 1)
            out[key] = text
        else:
            out[name] = [float(w) for w in words]
    return out


def write_pvd(path: str | Path, steps: Sequence[tuple[float, str | Path]], note: str = "") -> Path:
    """Write a ParaView collection (.pvd) listing (time, .vtu file) steps, paths relative to it;
    ``note`` (what the time is) goes into an XML comment."""
    path = Path(path)
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">']
    if note:
        lines.append(f"  <!-- {note.replace('--', '-')} -->")
    lines.append("  <Collection>")
    for time, file in steps:
        rel = Path(os.path.relpath(file, path.parent)) if Path(file).is_absolute() else Path(file)
        lines.append(f'    <DataSet timestep="{float(time)!r}" group="" part="0" file={quoteattr(rel.as_posix())}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines), encoding="utf-8")
    return path


def write_series(path: str | Path, solution, names: Sequence[str] | None = None,
                 points_per_element: int = 8, cases: Sequence[int] | None = None,
                 field_data: Sequence[dict] | None = None) -> Path:
    """Load cases of ``solution`` (all, or ``cases``) as ``<stem>_<name>.vtu`` files plus the
    ``.pvd`` that plays them (time = 0, 1, ...); each file's field data names its load case."""
    path = Path(path)
    cases = list(range(solution.n_cases)) if cases is None else list(cases)
    steps = []
    for k, case in enumerate(cases):
        label = names[k] if names else f"{case:03d}"
        file = path.with_name(f"{path.stem}_{label}.vtu")
        extra = dict(field_data[k]) if field_data else {}
        write_vtu(file, solution, case, points_per_element, {"load_case": str(label), **extra})
        steps.append((k, file.name))
    return write_pvd(path, steps, note="time = the index of the load case; FieldData load_case names it")
