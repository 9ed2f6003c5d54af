"""The space solver against CalculiX (`ccx` 2.20), B32R and B31 beams, on 3D frames with shear
deformation: a local check, skipped where the `ccx` executable is not installed
(`apt-get install calculix-ccx`; CI has none).  How decks are written and read, and why the
comparison sees solid mechanics rather than a beam theory: tests/test_calculix_crosscheck.py.

CalculiX expands each beam into solid elements (B32R: C3D20R, B31: C3D8I) through the section,
so its answer carries transverse shear as a solid does.  Ours is the Timoshenko beam with
Cowper's shear areas at nu = 0 (k = 5/6 for the rectangle, :func:`fem.shapes.rectangle`;
Poisson's ratio 0 in CalculiX too, as in the plane check) and Saint-Venant's J.

Mapping: CalculiX's section direction 1 (the line after *BEAM SECTION) is our local y
(vecxz x x, normalized), so its direction 2 = t x n1 is our local z; a RECT section's first
dimension lies along direction 1 (our b, along y), its second along 2 (our h, along z).  Frame
node k is CalculiX node k + 1.  Compared: the translations (.dat, *NODE PRINT U) of every frame
node, the largest difference relative to the largest translation.  Not used: CalculiX's
rotations and reactions at beam nodes (see the plane check), and applied moments: on a member
with a tilted section CalculiX 2.20 moves the node the wrong way under a tip moment (My = -40
N m at the end of a 0.7 m beam: u_y = +1.28e-4 m against our -2.34e-5, while the same beam under
tip forces agrees to 1.8e-4 and OpenSees, Frame3DD and PyNite agree with ours on moment loads
to 1e-11) -- a CalculiX matter not pursued here.

How close (measured, 8 B32R or 32 B31 per member):
- Shear: three cantilevers along x, y, z with tilted 40 x 70 mm sections (L/h = 8.6), tip
  forces: Timoshenko 3.0e-4 (B32R) and 6.9e-4 (B31) from CalculiX; Euler-Bernoulli 2.4e-3 and
  2.0e-3 (shear moves the tips by 2.7e-3).  Asserted: 1e-3 and 2e-3, Euler-Bernoulli at least
  3x farther (B32R).
- Torsion: CalculiX's expanded rectangle (one solid element through the section) is stiffer in
  torsion than Saint-Venant: G J_ccx / G J = 1.1785 (B32R, 4 to 16 per member), 1.180 (B31), for
  a 40 x 60 mm section whose J (series, 7.517e-7 m^4) matches sectionproperties (the shapes
  test); between J and the polar moment Iy + Iz (1.383 J).
- A 3D frame (column, a beam along x, a beam along y; tilted sections, forces at two nodes, the
  column in torsion): 4.4e-2 with Saint-Venant's J -- the torsion -- and 1.5e-3 (B32R), 1.3e-3
  (B31) with CalculiX's J_ccx measured above in the same run.  Asserted: 4e-3.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass, replace

import numpy as np
import pytest

from fem import SpaceFrameModel, SpaceSection
from fem.shapes import rectangle

CCX = shutil.which("ccx")
if CCX is None:
    pytest.skip("the CalculiX executable ccx is not installed (apt-get install calculix-ccx)",
                allow_module_level=True)

E = 200e9   # Pa; G = E / 2 (nu = 0)
TIMEOUT = 60.0


@dataclass(frozen=True)
class Frame:
    """A space frame of one section, clamped at node 0: nodes (n, 3); members (i, j, vecxz);
    loads node -> (fx, fy, fz, mx, my, mz); section ("RECT", (b, h)), b along local y, h along
    local z."""

    nodes: np.ndarray
    members: tuple
    loads: dict
    section: tuple

    def shape(self):
        return rectangle(*self.section[1], nu=0.0)


# a 3D frame: a column, a beam along x (two members), a beam along y out of its end
FRAME_3D = Frame(nodes=np.array([(0.0, 0.0, 0.0), (0.0, 0.0, 0.6), (0.7, 0.0, 0.6), (0.7, 0.5, 0.6), (0.35, 0.0, 0.6)]),
                 members=((0, 1, (1.0, 0.0, 0.0)), (1, 4, (0.0, 0.3, 1.0)), (4, 2, (0.0, 0.3, 1.0)),
                          (2, 3, (1.0, 0.0, 1.0))),
                 loads={3: (300.0, -400.0, -2000.0, 0.0, 0.0, 0.0), 4: (0.0, 1500.0, 500.0, 0.0, 0.0, 0.0)},
                 section=("RECT", (0.04, 0.06)))
# three cantilevers from one clamp, along x, y and z, their sections tilted, forces at the tips
CANTILEVERS = Frame(nodes=np.array([(0.0, 0.0, 0.0), (0.6, 0.0, 0.0), (0.0, 0.6, 0.0), (0.0, 0.0, 0.6)]),
                    members=((0, 1, (0.0, 0.6, 0.8)), (0, 2, (0.8, 0.0, -0.6)), (0, 3, (1.0, 1.0, 0.0))),
                    loads={1: (0.0, -1200.0, 900.0, 0.0, 0.0, 0.0), 2: (700.0, 0.0, -800.0, 0.0, 0.0, 0.0),
                           3: (-500.0, 1000.0, 0.0, 0.0, 0.0, 0.0)},
                    section=("RECT", (0.04, 0.07)))
# the column and the first beam of FRAME_3D, a torque on the column's top: its twist moves the
# beam's end along y by theta L
TORSION = Frame(nodes=FRAME_3D.nodes[:3], members=((0, 1, (1.0, 0.0, 0.0)), (1, 2, (0.0, 0.0, 1.0))),
                loads={1: (0.0, 0.0, 0.0, 0.0, 0.0, 100.0)}, section=FRAME_3D.section)


def local_y(frame: Frame, i: int, j: int, vecxz) -> np.ndarray:
    """Our local y of member i -> j: vecxz x x, normalized (CalculiX's section direction 1)."""
    y = np.cross(vecxz, frame.nodes[j] - frame.nodes[i])
    return y / np.linalg.norm(y)


def solve_ours(frame: Frame, shear: bool, J: float | None = None) -> np.ndarray:
    """(n_nodes, 3) translations of ``frame``, one exact element per member; ``J`` in place of
    Saint-Venant's where given."""
    m = SpaceFrameModel()
    for p in frame.nodes:
        m.add_node(*p)
    section = SpaceSection.from_shape(E, E / 2, frame.shape(), shear=shear)
    if J is not None:
        section = replace(section, J=J)
    for i, j, v in frame.members:
        m.add_beam(i, j, section, vecxz=v)
    m.fix(0)
    for node, load in frame.loads.items():
        m.add_load(node, *load)
    return m.solve().u[0][:, :3]


def ccx_deck(frame: Frame, element: str, n_elements: int) -> str:
    """The CalculiX deck: ``n_elements`` beams ``element`` per member (frame node k is node k + 1,
    inner nodes follow), one *BEAM SECTION per member with its direction 1 = our local y."""
    stride = 2 if element.startswith("B32") else 1
    X = frame.nodes
    coords = [tuple(p) for p in X]
    kind, dims = frame.section
    lines = []
    for e, (i, j, v) in enumerate(frame.members):
        ids = [i + 1]
        for k in range(1, stride * n_elements):
            coords.append(tuple(X[i] + (X[j] - X[i]) * k / (stride * n_elements)))
            ids.append(len(coords))
        ids.append(j + 1)
        lines += [f"*ELEMENT, TYPE={element}, ELSET=M{e}"]
        lines += [", ".join(str(n) for n in [1000 * (e + 1) + k, *ids[stride * k: stride * k + stride + 1]])
                  for k in range(n_elements)]
        lines += [f"*BEAM SECTION, ELSET=M{e}, MATERIAL=STEEL, SECTION={kind}", ", ".join(f"{d:.17g}" for d in dims),
                  ", ".join(f"{c:.17g}" for c in local_y(frame, i, j, v))]
    head = ["*NODE"] + [f"{k + 1}, {x:.17g}, {y:.17g}, {z:.17g}" for k, (x, y, z) in enumerate(coords)]
    head += ["*MATERIAL, NAME=STEEL", "*ELASTIC", f"{E:.17g}, 0.0"]
    tail = ["*NSET, NSET=NOUT", ", ".join(str(n + 1) for n in range(len(X))), "*BOUNDARY", "1, 1, 6",
            "*STEP", "*STATIC", "*CLOAD"]
    for node, load in frame.loads.items():
        tail += [f"{node + 1}, {d + 1}, {value:.17g}" for d, value in enumerate(load) if value != 0.0]
    tail += ["*NODE PRINT, NSET=NOUT", "U", "*END STEP"]
    return "\n".join(head + lines + tail) + "\n"


def solve_ccx(frame: Frame, element: str, n_elements: int, folder) -> np.ndarray:
    """(n_nodes, 3) translations of the frame nodes from CalculiX's .dat file."""
    (folder / "frame.inp").write_text(ccx_deck(frame, element, n_elements))
    done = subprocess.run([CCX, "-i", "frame"], cwd=folder, capture_output=True, text=True, timeout=TIMEOUT)
    if done.returncode != 0 or "ERROR" in done.stdout:
        raise RuntimeError(f"ccx failed (exit {done.returncode}): {done.stdout[-2000:]}")
    dat = (folder / "frame.dat").read_text()
    match = re.search(r"displacements \(vx,vy,vz\) for set NOUT and time.*?\n\n(.*?)(?:\n\n|\Z)", dat, re.S)
    assert match, "no displacement block in the .dat file"
    u = np.full((len(frame.nodes), 3), np.nan)
    for row in match.group(1).strip().splitlines():
        k, *values = row.split()
        u[int(k) - 1] = [float(v) for v in values[:3]]
    return u


def gap(a, b) -> float:
    """max |a - b| relative to max |b|."""
    return float(np.abs(a - b).max() / np.abs(b).max())


@pytest.mark.parametrize("element, n_elements, tolerance", [("B32R", 8, 1e-3), ("B31", 32, 2e-3)])
def test_tilted_cantilevers_match_calculix_with_shear(tmp_path, element, n_elements, tolerance):
    """Three stocky cantilevers (L/h = 8.6) along x, y, z, tilted sections, tip forces: ours
    with shear areas is CalculiX's solid answer to its discretization, Euler-Bernoulli is not."""
    theirs = solve_ccx(CANTILEVERS, element, n_elements, tmp_path)
    timoshenko = gap(solve_ours(CANTILEVERS, shear=True), theirs)
    assert timoshenko < tolerance
    if element == "B32R":
        assert gap(solve_ours(CANTILEVERS, shear=False), theirs) > 3 * timoshenko


def calculix_torsion_ratio(element: str, n_elements: int, folder) -> float:
    """CalculiX's torsional stiffness of the expanded section over G J (Saint-Venant): our twist
    of the column over CalculiX's, both read from the beam end's u_y = theta L."""
    return float(solve_ours(TORSION, shear=True)[2, 1] / solve_ccx(TORSION, element, n_elements, folder)[2, 1])


@pytest.mark.parametrize("element, n_elements", [("B32R", 8), ("B31", 32)])
def test_space_frame_matches_calculix_with_its_torsion_constant(tmp_path, element, n_elements):
    """The 3D frame (torsion, biaxial bending of tilted sections, shear): with CalculiX's own
    torsional stiffness (measured on the column alone, 1.18 G J) ours agrees to 1.5e-3; with
    Saint-Venant's J the frame's torsion makes it 4.4e-2."""
    ratio = calculix_torsion_ratio(element, n_elements, tmp_path)
    shape = FRAME_3D.shape()
    assert 1.1 < ratio < (shape.Iy + shape.Iz) / shape.J
    theirs = solve_ccx(FRAME_3D, element, n_elements, tmp_path)
    assert gap(solve_ours(FRAME_3D, shear=True, J=ratio * shape.J), theirs) < 4e-3
    assert gap(solve_ours(FRAME_3D, shear=True), theirs) > 1e-2
