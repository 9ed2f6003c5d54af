"""A VTK image (``.vti``, XML ImageData): fields on a uniform 3D grid of points, for ParaView (a
spatial machine's 3D workspace grid).  The arrays are inline base64 (little-endian Float64 after
a UInt64 byte count, as VTK writes them), so a NaN -- a value not known -- stays NaN."""
from __future__ import annotations

import base64
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
from numpy.typing import NDArray

from fem.files import atomic_path
from fem.vtk import field_data_xml, quoteattr


def write_image_data(path: str | Path, axes: Sequence[NDArray], fields: Mapping[str, NDArray],
                     field_data: dict | None = None) -> Path:
    """Write point ``fields`` (name -> (nx, ny, nz), the axes' order) on the uniform grid of
    ``axes`` (three (n,) arrays, m, each evenly spaced) to ``path``; NaN stays NaN (a value not
    known).  ``field_data``: text or numbers for the file's FieldData.  Written atomically."""
    axes = [np.asarray(a, dtype=float) for a in axes]
    shape = tuple(len(a) for a in axes)
    if len(axes) != 3 or min(shape) < 2:
        raise ValueError(f"a VTK image needs three axes of at least 2 points, got {shape}")
    spacing = [(a[-1] - a[0]) / (len(a) - 1) for a in axes]
    for a, step in zip(axes, spacing):
        if not np.allclose(np.diff(a), step, rtol=1e-9, atol=0.0):
            raise ValueError("a VTK image needs evenly spaced axes")
    extent = " ".join(f"0 {n - 1}" for n in shape)
    lines = ['<?xml version="1.0"?>',
             '<VTKFile type="ImageData" version="1.0" byte_order="LittleEndian" header_type="UInt64">',
             f'<ImageData WholeExtent="{extent}" Origin="{" ".join(repr(float(a[0])) for a in axes)}" '
             f'Spacing="{" ".join(repr(float(s)) for s in spacing)}">']
    if field_data:
        lines.append(field_data_xml(field_data).rstrip("\n"))
    lines += [f'<Piece Extent="{extent}">', "<PointData>"]
    for name, values in fields.items():
        values = np.asarray(values, dtype=float)
        if values.shape != shape:
            raise ValueError(f"field {name!r}: shape {values.shape}, the grid is {shape}")
        data = np.ascontiguousarray(values.transpose(2, 1, 0), dtype="<f8").tobytes()  # VTK runs x fastest
        block = base64.b64encode(np.array([len(data)], dtype="<u8").tobytes() + data).decode("ascii")
        lines.append(f'<DataArray type="Float64" Name={quoteattr(name)} format="binary">{block}</DataArray>')
    lines += ["</PointData>", "</Piece>", "</ImageData>", "</VTKFile>", ""]
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines), encoding="utf-8")
    return path
