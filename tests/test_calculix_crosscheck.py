"""fem's frame solver against CalculiX (`ccx` 2.20), an independent FE code: a local check,
skipped where the `ccx` executable is not installed (`apt-get install calculix-ccx`; CI has none).

Each frame is described once (`Frame`) and built twice: in `fem` with one exact Euler-Bernoulli
element per member, and as a CalculiX input deck (in pytest's temporary folder) of B32R beams,
4 per member (quadratic, reduced integration), or B31 (linear).  CalculiX expands every beam
into solid elements (B32R: C3D20R, B31: C3D8I, one through the section) tied to the beam nodes
by constraints, so its answer is that of solid mechanics: it carries transverse shear, which the
Euler-Bernoulli element leaves out.  The members are slender (L/h = 50 or more, h the section's
depth in the plane), so shear adds 3EI / (k G A L^2) = 2.4e-4 of a cantilever's deflection at
L/h = 50, and the differences measured here are 1e-4 to 7e-4.  A concentrated force also
deforms the expanded section where it enters: an axial tip load moves 1.3e-3 more than P L / EA
at 4 B32R elements on L/h = 50, 5.7e-3 at 16 -- so 4 per member, where B32R's bending has
converged (the cantilever's tip deflection is the same to 3e-6 from 5 to 80 elements).
Poisson's ratio is 0 (fem's beam has none): with nu = 0.3 the B32R results are stiffer by
~0.1 / (elements per member) -- measured 1.1e-2 at 10 and 1.4e-3 at 80 on the cantilever,
4.5e-2 at 4 and 5.2e-3 at 32 on the portal frame -- an artefact of the expansion that scales
with the element's length (the held sections at a support or a load stopping the lateral
contraction over the element next to them), not of the beam.  The measured differences and the
tolerances (about three times them; 1e-5 or 2e-5 where they are at the output's rounding) are in
each test's docstring.

What is compared: the displacements (u_y, u_z) and rotations theta_x of the loaded nodes and
the joints, and the support reactions (f_y, f_z, m_x); each kind's largest difference relative
to its largest value in fem.  Translations come from the .dat file (*NODE PRINT U); rotations
from the .frd file's expanded nodes (*NODE FILE, OUTPUT=3D) by `section_rotation`; reactions
from the section forces at the support (*EL FILE, SECTION FORCES, a second run: CalculiX writes
those or the expanded nodes, not both).  CalculiX's own reaction output (RF) is not used: at a
clamped beam node it is wrong unless the member runs along CalculiX's global y axis (measured:
2500 N for 0 on a vertical cantilever; cf. CalculiX issues 16 and 163 on GitHub).

Mapping: fem's plane (y, z) is CalculiX's x = 0 plane, fem's theta_x CalculiX's rotation about
x (DOF 4); every section's 1-direction is x, its depth h in the plane.  Out of the plane every
support also holds u_x and the rotations about y and z; a hinge ties u_x, u_y, u_z and those
two rotations, leaving theta_x free.
"""
from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from fem import FrameModel, Section

CCX = shutil.which("ccx")
if CCX is None:
    pytest.skip("the CalculiX executable ccx is not installed (apt-get install calculix-ccx)",
                allow_module_level=True)

E = 200e9  # Pa
TIMEOUT = 60.0  # s, for one ccx run (each takes 0.03-0.5 s)


@dataclass(frozen=True)
class Frame:
    """A plane frame of one rectangular section (b out of the plane, h in it), SI units.

    nodes: (y, z) of each node; members: (i, j) pairs, each a straight member; supports:
    node -> "clamp" or "pin", each at the end of one member; loads: node -> (f_y, f_z, m_x);
    hinges: pairs of coincident nodes that share their translations only; compared: the nodes
    whose displacements are compared (the loaded nodes where empty)."""

    nodes: tuple[tuple[float, float], ...]
    members: tuple[tuple[int, int], ...]
    supports: dict[int, str]
    loads: dict[int, tuple[float, float, float]]
    hinges: tuple[tuple[int, int], ...] = ()
    compared: tuple[int, ...] = ()
    b: float = 0.02
    h: float = 0.04


def solve_fem(frame: Frame) -> tuple[np.ndarray, np.ndarray]:
    """(n_nodes, 3) displacements (u_y, u_z, theta_x) and reactions (f_y, f_z, m_x) in fem, one
    exact element per member."""
    model = FrameModel()
    for y, z in frame.nodes:
        model.add_node(y, z)
    section = Section(E=E, A=frame.b * frame.h, I=frame.b * frame.h**3 / 12)
    for i, j in frame.members:
        model.add_member(i, j, section, n_elements=1)
    for node, kind in frame.supports.items():
        model.fix(node, ("uy", "uz", "rx") if kind == "clamp" else ("uy", "uz"))
    for a, b in frame.hinges:
        model.revolute(a, b)
    for node, (fy, fz, mx) in frame.loads.items():
        model.add_load(node, fy=fy, fz=fz, mx=mx)
    solution = model.solve()
    return solution.u[0], solution.reactions(0)


def ccx_deck(frame: Frame, element: str, n_elements: int, output: str) -> str:
    """The CalculiX input deck of ``frame``: ``n_elements`` beams ``element`` per member; frame
    node k is CalculiX node k + 1, the members' inner nodes follow.  ``output`` "3D": the
    expanded nodes' displacements in the .frd file; "sections": the section forces at the beam
    nodes (CalculiX writes one or the other, not both)."""
    quadratic = element.startswith("B32")
    coords = [(0.0, y, z) for y, z in frame.nodes]
    rows = []
    for i, j in frame.members:
        a, b = np.asarray(frame.nodes[i]), np.asarray(frame.nodes[j])
        stride = 2 if quadratic else 1
        ids = [i + 1]
        for k in range(1, stride * n_elements):
            y, z = a + (b - a) * k / (stride * n_elements)
            coords.append((0.0, y, z))
            ids.append(len(coords))
        ids.append(j + 1)
        rows += [ids[stride * e: stride * e + stride + 1] for e in range(n_elements)]
    lines = ["*NODE"] + [f"{k + 1}, {x:.17g}, {y:.17g}, {z:.17g}" for k, (x, y, z) in enumerate(coords)]
    lines += [f"*ELEMENT, TYPE={element}, ELSET=EALL"]
    lines += [", ".join(str(v) for v in [e + 1, *row]) for e, row in enumerate(rows)]
    lines += ["*MATERIAL, NAME=STEEL", "*ELASTIC", f"{E:.17g}, 0.0",
              "*BEAM SECTION, ELSET=EALL, MATERIAL=STEEL, SECTION=RECT",
              f"{frame.b:.17g}, {frame.h:.17g}", "1.0, 0.0, 0.0"]
    lines += ["*NSET, NSET=NOUT", ", ".join(str(n + 1) for n in range(len(frame.nodes)))]
    lines += ["*BOUNDARY"]
    for node, kind in frame.supports.items():
        held = (1, 2, 3, 4, 5, 6) if kind == "clamp" else (1, 2, 3, 5, 6)
        lines += [f"{node + 1}, {d}, {d}" for d in held]
    if frame.hinges:
        lines += ["*EQUATION"]
        for a, b in frame.hinges:
            for d in (1, 2, 3, 5, 6):
                lines += ["2", f"{a + 1}, {d}, 1.0, {b + 1}, {d}, -1.0"]
    lines += ["*STEP", "*STATIC", "*CLOAD"]
    for node, load in frame.loads.items():
        lines += [f"{node + 1}, {d}, {value:.17g}" for d, value in zip((2, 3, 4), load) if value != 0.0]
    lines += ["*NODE PRINT, NSET=NOUT", "U"]
    if output == "3D":
        lines += ["*NODE FILE, OUTPUT=3D", "U"]
    else:
        lines += ["*NODE FILE, OUTPUT=2D", "U", "*EL FILE, SECTION FORCES", "S"]
    return "\n".join(lines + ["*END STEP"]) + "\n"


def run_ccx(deck: str, folder: Path) -> tuple[str, str]:
    """Run ccx on ``deck`` in ``folder``; the .dat and .frd texts."""
    (folder / "frame.inp").write_text(deck)
    done = subprocess.run([CCX, "-i", "frame"], cwd=folder, capture_output=True, text=True, timeout=TIMEOUT)
    dat, frd = folder / "frame.dat", folder / "frame.frd"
    if done.returncode != 0 or "ERROR" in done.stdout or not frd.is_file():
        raise RuntimeError(f"ccx failed (exit {done.returncode}): {done.stdout[-2000:]}")
    return dat.read_text(), frd.read_text()


def dat_displacements(dat: str) -> dict[int, np.ndarray]:
    """node -> (u_x, u_y, u_z) of the .dat file's *NODE PRINT U block."""
    match = re.search(r"displacements \(vx,vy,vz\) for set NOUT and time.*?\n\n(.*?)(?:\n\n|\Z)", dat, re.S)
    assert match, "no displacement block in the .dat file"
    rows = [line.split() for line in match.group(1).strip().splitlines()]
    return {int(r[0]): np.array([float(v) for v in r[1:4]]) for r in rows}


def frd_blocks(frd: str) -> tuple[dict[int, np.ndarray], dict[str, dict[int, np.ndarray]]]:
    """The node coordinates and the result blocks (DISP, STRESS, ...) of a .frd file, each
    node -> its values (the fixed columns of the format: I10 after " -1", then E12.5 each)."""
    coords, results, current = {}, {}, None
    for line in frd.splitlines():
        if line.startswith("    2C"):
            current = coords
        elif line.startswith(" -4  "):
            current = results.setdefault(line.split()[1], {})
        elif line.startswith(" -1") and current is not None:
            n = (len(line.rstrip()) - 13) // 12
            current[int(line[3:13])] = np.array([float(line[13 + 12 * k: 25 + 12 * k]) for k in range(n)])
        elif line.startswith(" -3"):
            current = None
    return coords, results


def section_rotation(xyz: np.ndarray, disp: np.ndarray, p: np.ndarray, t: np.ndarray, b: float, h: float) -> float:
    """theta_x of the expanded section at p of a member along unit t (in the y-z plane).

    The section's nodes lie in the plane through p normal to t, at (x, s) = (+-b/2 or 0, +-h/2
    or 0) along e_x and n = e_x x t (found to 1 % of the section: the .frd file writes
    coordinates to 6 digits).  A rigid rotation moves them by u . t = -theta s, and
    theta = -(integral of (u . t) s dA) / (integral of s^2 dA), the integrals taken with the
    face's own interpolation: node weights int N_i s dA proportional to eta_i / 3 at the corners
    of a bilinear face (C3D8I, from B31), and 1/9 at the corners and 4/9 at the mid-side nodes
    eta = +-1 of a serendipity face (C3D20R, from B32R).  So a section that warps under the
    nodal forces of a load or a support gives the rotation the beam's moment works on."""
    n = np.array([-t[1], t[0]])
    d = xyz[:, 1:] - p
    along, s, x = d @ t, d @ n, xyz[:, 0]
    on = (np.abs(along) < 1e-2 * h) & (np.abs(s) < 0.51 * h) & (np.abs(x) < 0.51 * b)
    eta, xi = 2 * s[on] / h, 2 * x[on] / b
    edge = np.abs(np.abs(eta) - 1) < 1e-2
    corner, middle = edge & (np.abs(np.abs(xi) - 1) < 1e-2), edge & (np.abs(xi) < 1e-2)
    weight = np.where(corner, 1 / 9 if middle.any() else 1 / 3, np.where(middle, 4 / 9, 0.0)) * eta
    return float(-(weight @ (disp[on][:, 1:] @ t)) / (weight @ s[on]))


def member_ends(frame: Frame, node: int) -> list[tuple[np.ndarray, int]]:
    """(unit tangent i -> j, +1 where the member starts at ``node``, -1 where it ends there)."""
    out = []
    for i, j in frame.members:
        if node in (i, j):
            t = np.subtract(frame.nodes[j], frame.nodes[i], dtype=float)
            out.append((t / np.linalg.norm(t), 1 if i == node else -1))
    return out


def solve_ccx(frame: Frame, element: str, n_elements: int, folder: Path) -> tuple[np.ndarray, np.ndarray]:
    """(n_nodes, 3) displacements and reactions of ``frame`` from CalculiX, in fem's layout.

    Translations: the .dat file's *NODE PRINT U.  Rotation at a node: the mean over the member
    ends at it of `section_rotation` (NaN at a hinge's two nodes, whose sections may
    coincide).  Reactions: from the section forces at the support's beam node (the .frd file's
    STRESS block under *EL FILE, SECTION FORCES: shear along the local 2-direction
    n2 = t x e_x, normal force, moment about the local 1-direction e_x, on the face whose outward
    normal is t), so the support exerts -(N t + V n2) and -M on a member starting there, + on a
    member ending there.  (Not CalculiX's RF: see the module's docstring.)"""
    n = len(frame.nodes)
    u, reactions = np.full((n, 3), np.nan), np.zeros((n, 3))
    dat, frd = run_ccx(ccx_deck(frame, element, n_elements, "3D"), folder)
    for node, values in dat_displacements(dat).items():
        u[node - 1, :2] = values[1:]
    coords, results = frd_blocks(frd)
    ids = sorted(coords)
    xyz = np.array([coords[k] for k in ids])
    disp = np.array([results["DISP"][k][:3] for k in ids])
    hinged = {k for pair in frame.hinges for k in pair}
    for node in set(range(n)) - hinged:
        p = np.asarray(frame.nodes[node], dtype=float)
        u[node, 2] = np.mean([section_rotation(xyz, disp, p, t, frame.b, frame.h) for t, _ in member_ends(frame, node)])
    _, results = frd_blocks(run_ccx(ccx_deck(frame, element, n_elements, "sections"), folder)[1])
    for node in frame.supports:
        (t, sign), = member_ends(frame, node)
        V, N, M = results["STRESS"][node + 1][[1, 2, 4]]
        reactions[node, :2] = -sign * (N * t + V * np.array([t[1], -t[0]]))
        reactions[node, 2] = -sign * M
    return u, reactions


def differences(frame: Frame, element: str, n_elements: int, folder: Path) -> dict[str, float]:
    """The largest |CalculiX - fem| of each kind, relative to the largest |fem value| of that
    kind: translations and rotations of the compared nodes (rotations not at a hinge), forces
    and moments of the supports.  A kind that is zero throughout (the reaction forces under a
    pure moment) is scaled by the other kind of its pair and the longest member L."""
    u_fem, r_fem = solve_fem(frame)
    u_ccx, r_ccx = solve_ccx(frame, element, n_elements, folder)
    nodes = list(frame.compared or frame.loads)
    turned = [k for k in nodes if all(k not in pair for pair in frame.hinges)]
    held = list(frame.supports)
    assert np.all(np.isfinite(u_ccx[nodes, :2])) and np.all(np.isfinite(u_ccx[turned, 2]))
    L = max(np.hypot(*np.subtract(frame.nodes[j], frame.nodes[i])) for i, j in frame.members)
    pairs = {"translation": (u_fem[nodes, :2], u_ccx[nodes, :2]), "rotation": (u_fem[turned, 2], u_ccx[turned, 2]),
             "force": (r_fem[held, :2], r_ccx[held, :2]), "moment": (r_fem[held, 2], r_ccx[held, 2])}
    size = {kind: np.abs(ours).max(initial=0.0) for kind, (ours, _) in pairs.items()}
    other = {"translation": size["rotation"] * L, "rotation": size["translation"] / L,
             "force": size["moment"] / L, "moment": size["force"] * L}
    return {kind: float(np.abs(theirs - ours).max(initial=0.0) / (size[kind] or other[kind]))
            for kind, (ours, theirs) in pairs.items()}


def assert_agree(frame: Frame, folder: Path, tolerance: dict[str, float], element: str = "B32R",
                 n_elements: int = 4) -> None:
    """Each kind's difference (`differences`) below its tolerance; the message gives them all."""
    found = differences(frame, element, n_elements, folder)
    assert all(found[kind] < tol for kind, tol in tolerance.items()), found


L_CANTILEVER = 2.0  # m, L / h = 50
PORTAL = Frame(nodes=((0.0, 0.0), (0.0, 2.0), (3.0, 2.0), (3.0, 0.0)), members=((0, 1), (1, 2), (2, 3)),
               supports={0: "clamp", 3: "clamp"}, loads={1: (1000.0, 0.0, 0.0)}, compared=(1, 2))


def test_cantilever_tip_force_matches_calculix(tmp_path):
    """A cantilever (L = 2 m, h = 0.04 m, b = 0.02 m: L/h = 50) under a tip force of 100 N.

    fem gives P L^3 / 3EI; CalculiX adds the shear deflection, measured 2.0e-4 of it (Timoshenko
    beam theory: 3EI / (k G A L^2) = 2.4e-4 with k = 5/6, nu = 0).  The tip rotation, which shear
    does not change, agrees to 2e-16; the root reactions to 4.0e-5 (force) and 5e-6 (moment), the
    accuracy of CalculiX's section forces.  Asserted: 6e-4, 2e-5, 1.5e-4, 2e-5."""
    frame = Frame(nodes=((0.0, 0.0), (L_CANTILEVER, 0.0)), members=((0, 1),), supports={0: "clamp"},
                  loads={1: (0.0, -100.0, 0.0)})
    assert_agree(frame, tmp_path, {"translation": 6e-4, "rotation": 2e-5, "force": 1.5e-4, "moment": 2e-5})


def test_cantilever_tip_moment_matches_calculix(tmp_path):
    """The same cantilever under a tip moment of 50 N m: pure bending, where the Euler-Bernoulli
    beam is exact in solid mechanics too (nu = 0: plane sections stay plane, no shear).
    Measured: tip deflection M L^2 / 2EI to 1e-14, rotation M L / EI to 0 (the .dat and .frd
    digits), root moment 6e-6, root force 2e-10 (of M / L).  Asserted: 1e-5, 1e-5, 1e-5, 2e-5."""
    frame = Frame(nodes=((0.0, 0.0), (L_CANTILEVER, 0.0)), members=((0, 1),), supports={0: "clamp"},
                  loads={1: (0.0, 0.0, 50.0)})
    assert_agree(frame, tmp_path, {"translation": 1e-5, "rotation": 1e-5, "force": 1e-5, "moment": 2e-5})


def test_portal_frame_under_a_horizontal_load_matches_calculix(tmp_path):
    """A portal frame, clamped feet, columns 2 m and beam 3 m (L/h = 50 and 75), 1 kN along y at
    the top of a column; the displacements and rotations of both corners, the two clamps'
    reactions.  Measured: translations 6.1e-4 (the sway, larger in CalculiX: the members'
    shear), rotations 3.2e-4, reaction forces 6.0e-5, moments 4.0e-5.  Asserted: 2e-3, 1e-3,
    2e-4, 1.5e-4."""
    assert_agree(PORTAL, tmp_path, {"translation": 2e-3, "rotation": 1e-3, "force": 2e-4, "moment": 1.5e-4})


def test_two_bay_frame_with_a_hinge_matches_calculix(tmp_path):
    """Two bays of 3 m, columns 2 m (clamped, clamped, pinned feet), the left beam pinned to the
    middle column's top (a hinge: two coincident nodes, a revolute in fem, *EQUATION on the
    translations in CalculiX), 1 kN along y at the left corner and 2 kN down at mid-span of the
    right beam.  The hinge matters: made rigid, fem's displacements change by 16-100 % and its
    reactions by 15-29 %.  Measured: translations 6.8e-4, rotations 9.3e-5 (not at the hinge,
    whose two end sections coincide in CalculiX's expansion), reaction forces 5.8e-5, moments
    1.8e-4.  Asserted: 2e-3, 3e-4, 2e-4, 6e-4."""
    frame = Frame(nodes=((0.0, 0.0), (0.0, 2.0), (3.0, 2.0), (3.0, 2.0), (3.0, 0.0), (6.0, 2.0), (6.0, 0.0), (4.5, 2.0)),
                  members=((0, 1), (1, 2), (4, 3), (3, 7), (7, 5), (6, 5)), hinges=((2, 3),),
                  supports={0: "clamp", 4: "clamp", 6: "pin"}, loads={1: (1000.0, 0.0, 0.0), 7: (0.0, -2000.0, 0.0)},
                  compared=(1, 2, 3, 5, 7))
    assert_agree(frame, tmp_path, {"translation": 2e-3, "rotation": 3e-4, "force": 2e-4, "moment": 6e-4})


def test_machine_like_frame_matches_calculix(tmp_path):
    """A frame like the 2PRR-PPR: a platform of three 1 m arms from P to A, B and C (L/h = 50,
    h = b = 0.02 m) on three legs pinned to the ground, two inclined (1.8 m) and one horizontal
    (2 m), every joint rigid; a wrench (50 N, 50 N, 5 N m) at P.  Compared: P, A, B, C and the
    three pins' reactions.  Measured: translations 1.4e-4, rotations 5.5e-5, support forces
    4.6e-5, support moments 3e-7 (of f L: the pins carry none).  Asserted: 5e-4, 2e-4, 1.5e-4,
    1e-5."""
    frame = Frame(nodes=((0.0, 1.5), (1.0, 1.5), (-1.0, 1.5), (0.0, 2.5), (2.0, 0.0), (-2.0, 0.0), (2.0, 2.5)),
                  members=((1, 0), (0, 2), (0, 3), (4, 1), (5, 2), (6, 3)), supports={4: "pin", 5: "pin", 6: "pin"},
                  loads={0: (50.0, 50.0, 5.0)}, compared=(0, 1, 2, 3), b=0.02, h=0.02)
    assert_agree(frame, tmp_path, {"translation": 5e-4, "rotation": 2e-4, "force": 1.5e-4, "moment": 1e-5})


def test_portal_frame_with_linear_b31_beams_matches_calculix(tmp_path):
    """The portal frame with CalculiX's linear B31 beams (expanded into C3D8I), 32 per member.
    They converge at O(h^2) from the stiff side to the B32R answer (sway at 4, 8, 16, 32
    elements: 5.7e-2, 1.4e-2, 3.0e-3, 3.0e-4 from fem).  Their section forces are element-centre
    values, so a clamp's moment is off by V L_e / 2 (2.6e-2 here) and is not compared.
    Measured at 32: translations 3.0e-4, rotations 6.2e-4, reaction forces 4.4e-5.  Asserted:
    1e-3, 2e-3, 1.5e-4."""
    assert_agree(PORTAL, tmp_path, {"translation": 1e-3, "rotation": 2e-3, "force": 1.5e-4}, element="B31", n_elements=32)
