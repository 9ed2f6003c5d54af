"""Chains of beams in a batch: found once per topology, each one super-element.

A chain is a path of beams through nodes that carry nothing else (no constraint, spring or
load).  Its stiffness between its end nodes is the inverse of its flexibility as a cantilever
clamped at its first node (the force method: exact, it equals eliminating the interior nodes).
A *straight* chain -- its interior nodes on the line between its ends at fixed fractions, as
:meth:`fem.FrameModel.add_member` makes them -- has, in its own axes (x' from its first node to
its last, length L), the flexibility

    F = [[L a, 0, 0], [0, L^3 b3 + L s, L^2 b2], [0, L^2 b2, L b1]]

(s the shear flexibility sum of Timoshenko sections, ``Section.As``; 0 without) with constants from the section laws, summed once (:func:`straighten`): per model it needs
only its end points.  Any other chain is summed element by element (:func:`general_stiffness`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .assembly import balanced_flexibility
from .errors import ModelError
from .sections import unit_flexibility_with_shear

STRAIGHT_TOL = 1.0e-12
"""A chain whose interior nodes lie within this fraction of its length of the line between its
ends, at their template fractions, is straight."""


@dataclass(frozen=True)
class Chain:
    """Beams in series from node ``nodes[0]`` to ``nodes[-1]``; ``flip[k]``: beam k runs j -> i.

    ``fractions``: where the nodes sit along the chain (0 .. 1) in the template, and
    ``straight``: whether they lie on the line between its ends (then ``constants`` holds the
    flexibility sums (a, b1, b2, b3) of the real sections, ``balanced`` those of the balanced
    element, :func:`fem.assembly.balanced_flexibility`).
    """

    nodes: tuple[int, ...]
    beams: tuple[int, ...]
    flip: tuple[bool, ...]
    straight: bool = False
    fractions: tuple[float, ...] = ()
    constants: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    balanced: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    determinant: float = 0.0
    """b1 b3 - b2^2 of ``constants`` (the bending flexibility's determinant over L^4)."""
    shear: float = 0.0
    """s = sum_k dt_k int dt / (G As) of the elements (Timoshenko: F_11 gains L s); 0 without As."""


def straighten(model, chain: Chain, unit: NDArray) -> Chain:
    """The chain with its fractions, and its flexibility constants where it is straight."""
    xy = np.asarray(model.nodes, dtype=float)[list(chain.nodes)]
    span = xy[-1] - xy[0]
    L = float(np.hypot(*span))
    t = (xy - xy[0]) @ span / (L * L)
    off = np.abs(span[0] * (xy[:, 1] - xy[0, 1]) - span[1] * (xy[:, 0] - xy[0, 0])) / (L * L)
    straight = bool(np.all(off <= STRAIGHT_TOL) and np.all(np.diff(t) > 0))
    if not straight:
        return Chain(chain.nodes, chain.beams, chain.flip, False, tuple(t))
    dt = np.diff(t)
    rest = 1.0 - t[1:]                      # from each element's far end to the chain's last node
    u = unit[:, list(chain.beams)]
    flip = np.array(chain.flip)
    u2 = np.where(flip, u[1] - u[2], u[2])  # a flipped element is loaded at its i end
    u3 = np.where(flip, u[1] - 2 * u[2] + u[3], u[3])
    real = (float(np.sum(u[0] * dt)), float(np.sum(u[1] * dt)), float(np.sum(u2 * dt**2 + u[1] * dt * rest)),
            float(np.sum(u3 * dt**3 + 2 * u2 * dt**2 * rest + u[1] * dt * rest**2)))
    # balanced element (EA/L = 12 EI/L^3 = 1): a0 = 1, b0 = 12/l^2, b1 = 6/l, b2 = 4 with l = dt L
    balanced = (float(len(dt)), float(np.sum(12.0 / dt**2)), float(np.sum(6.0 / dt + 12.0 * rest / dt**2)),
                float(np.sum(4.0 + 12.0 * rest / dt + 12.0 * rest**2 / dt**2)))
    with np.errstate(all="ignore"):
        a, b1, b2, b3 = (np.longdouble(v) for v in real)
        determinant = float(b1 * b3 - b2 * b2)
    shear = float(np.sum(u[4] * dt))          # a shear flexibility is the same loaded at either end
    return Chain(chain.nodes, chain.beams, chain.flip, True, tuple(t), real, balanced, determinant, shear)


def find_chains(model, keep: set[int]) -> list[Chain]:
    beams = [(int(b[0]), int(b[1])) for b in model.beams]
    incident: dict[int, list[int]] = {}
    for k, (i, j) in enumerate(beams):
        incident.setdefault(i, []).append(k)
        incident.setdefault(j, []).append(k)
    interior = {n for n, ks in incident.items() if len(ks) == 2 and n not in keep}
    used: set[int] = set()
    chains = []
    for start_beam in range(len(beams)):
        if start_beam in used:
            continue
        # walk back from start_beam to the chain's first node
        k, node = start_beam, beams[start_beam][0]
        while node in interior:
            other = [b for b in incident[node] if b != k][0]
            if other == start_beam:
                break  # a closed ring of interior nodes: start anywhere
            k = other
            node = beams[k][0] if beams[k][1] == node else beams[k][1]
        nodes, members, flips = [node], [], []
        while True:
            i, j = beams[k]
            flip = i != node
            node = i if flip else j
            nodes.append(node)
            members.append(k)
            flips.append(flip)
            used.add(k)
            if node not in interior:
                break
            k = [b for b in incident[node] if b != k][0]
            if k in used:
                raise ModelError(f"beams form a closed ring through node {node} with nothing else attached: "
                                 "a ring of beams needs a support, spring or constraint on one of its nodes")
        chains.append(Chain(tuple(nodes), tuple(members), tuple(flips)))
    return chains


def unit_flexibilities(model) -> NDArray[np.float64]:
    """(5, m) per-length flexibility integrals of every beam, the shear row last
    (:func:`fem.sections.unit_flexibility_with_shear`; they do not change with the pose)."""
    table = np.asarray(model.beams, dtype=float).reshape(-1, 6)
    unit = np.empty((5, len(table)))
    for k, section in enumerate(model.sections):
        rows = np.flatnonzero(table[:, 2].astype(int) == k)
        if rows.size:
            unit[:, rows] = unit_flexibility_with_shear(section, table[rows, 3], table[rows, 4], model.taper)
    return unit


def chain_flexibility(flex: NDArray, direction: NDArray, lever: NDArray) -> NDArray[np.float64]:
    """Flexibility (3x3, global axes) of chains of beams clamped at their first node and loaded
    at their last, by the force method; entries as an array (3, 3, ...).

    For an end load Q = (F_y, F_z, M) at the last node, element k carries at its end towards
    the load q_k = H_k Q in its local axes, with rows h0 = (c, s, 0), h1 = (-s, c, 0),
    h2 = (-r_z, r_y, 1) (c, s: the element's direction; r: from the element's end to the last
    node).  The complementary energy is Q^T (sum_k H_k^T F_k H_k) Q / 2, so (Engesser) the chain
    flexibility is sum_k H_k^T F_k H_k with F_k = [[a0, 0, 0], [0, b2, b1], [0, b1, b0]].

    Parameters
    ----------
    flex : (4, ..., length)         (a0, b0, b1, b2) of each element, clamped at its end away from the load
    direction : (2, ..., length)    (c, s) of each element, pointing towards the load
    lever : (2, ..., length)        r = x_last - x_(element end towards the load)
    """
    a0, b0, b1, b2 = flex
    c, s = direction
    h0 = (c, s, 0.0)
    h1 = (-s, c, 0.0)
    h2 = (-lever[1], lever[0], 1.0)
    F = np.empty((3, 3) + np.shape(c)[:-1], dtype=np.result_type(a0, c))
    for i in range(3):
        for j in range(i, 3):
            term = (a0 * h0[i] * h0[j] + b2 * h1[i] * h1[j] + b1 * (h1[i] * h2[j] + h2[i] * h1[j])
                    + b0 * h2[i] * h2[j])
            F[i, j] = F[j, i] = np.sum(term, axis=-1)
    return F


def inverse_sym3(F: NDArray) -> NDArray[np.float64]:
    """Inverse of symmetric positive definite 3x3 matrices given as entries (3, 3, ...), taken on
    the diagonally scaled matrix (entries ~1: its determinant neither under- nor overflows where
    the flexibilities are ~1e-150)."""
    s = 1.0 / np.sqrt(np.stack([F[0, 0], F[1, 1], F[2, 2]]))
    return _inverse_sym3(F * s[:, None] * s[None, :]) * s[:, None] * s[None, :]


def _inverse_sym3(F: NDArray) -> NDArray[np.float64]:
    a, b, c, d, e, f = F[0, 0], F[0, 1], F[0, 2], F[1, 1], F[1, 2], F[2, 2]
    A, B, C = d * f - e * e, c * e - b * f, b * e - c * d
    D, E, G = a * f - c * c, b * c - a * e, a * d - b * b
    det = a * A + b * B + c * C
    K = np.empty_like(F)
    K[0, 0], K[0, 1], K[0, 2] = A, B, C
    K[1, 0], K[1, 1], K[1, 2] = B, D, E
    K[2, 0], K[2, 1], K[2, 2] = C, E, G
    return K / det


def straight_stiffness(chain: Chain, L: NDArray, balanced: bool) -> dict[str, NDArray]:
    """k00, k11, k12, k22 of a straight chain of length L (n,), in its own axes (x' along it):
    the inverse of F = [[L a, 0, 0], [0, L^3 b3 + L s, L^2 b2], [0, L^2 b2, L b1]] (the balanced
    model: [[n_el, 0, 0], [0, b3, L b2], [0, L b2, L^2 b1]] / ..., see :func:`straighten`)."""
    if balanced:
        n_el, b1, b2, b3 = chain.balanced
        D = b1 * b3 - b2 * b2
        return {"00": np.full_like(L, 1.0 / n_el), "11": np.full_like(L, b1 / D), "12": -b2 * L / D,
                "22": b3 * L * L / D}
    a, b1, b2, b3 = chain.constants
    D = chain.determinant
    if chain.shear:   # det F / L^2 = L^2 D + b1 s: two positive terms, no cancellation
        d = L * L * D + b1 * chain.shear
        return {"00": 1.0 / (a * L), "11": b1 / (L * d), "12": -b2 / d, "22": (L * L * b3 + chain.shear) / (L * d)}
    return {"00": 1.0 / (a * L), "11": b1 / (D * L**3), "12": -b2 / (D * L * L), "22": b3 / (D * L)}


def general_stiffness(unit: NDArray, chain: Chain, x: NDArray, e0: NDArray, e1: NDArray,
                      balanced: bool) -> dict[str, NDArray]:
    """The 3 x 3 stiffness of any chain in its own axes from its node coordinates x (n, length + 1, 2),
    element by element (force method, :func:`chain_flexibility`)."""
    delta = x[:, 1:] - x[:, :-1]                           # element vectors towards the load
    L = np.hypot(delta[..., 0], delta[..., 1])
    d = delta / L[..., None]
    lever = x[:, -1:] - x[:, 1:]                           # to the last node, (n, length, 2)
    e0, e1 = e0[:, None], e1[:, None]
    sine = e0 * d[..., 1] - e1 * d[..., 0]                 # element directions in the chain's axes
    straight = np.all(np.abs(sine) < STRAIGHT_TOL, axis=-1, keepdims=True)
    direction = np.stack([e0 * d[..., 0] + e1 * d[..., 1], np.where(straight, 0.0, sine)])
    across = np.where(straight, 0.0, e0 * lever[..., 1] - e1 * lever[..., 0])
    lever_local = np.stack([e0 * lever[..., 0] + e1 * lever[..., 1], across])
    if balanced:
        a0, b0, b1, b2 = balanced_flexibility(L)
    else:
        u = unit[:, list(chain.beams)]     # (4, length), element i -> j
        a0, b0, b1, b2 = u[0] * L, u[1] * L, u[2] * L**2, u[3] * L**3
        flip = np.array(chain.flip)                         # loaded at its i end: (L - s)^k -> s^k
        b1, b2 = np.where(flip, L * b0 - b1, b1), np.where(flip, L * L * b0 - 2 * L * b1 + b2, b2)
        if np.any(u[4]):
            b2 = b2 + u[4] * L                              # Timoshenko: the shear flexibility
    k = inverse_sym3(chain_flexibility(np.stack([a0, b0, b1, b2]), direction, lever_local))
    return {f"{r}{s}": k[r, s] for r in range(3) for s in range(r, 3)}


def on_line(chain: Chain, x_full: NDArray) -> bool:
    """Whether every model has the chain's interior nodes at their template fractions of the
    line between its ends (to STRAIGHT_TOL of its length)."""
    x = x_full[:, list(chain.nodes)]
    span = x[:, -1] - x[:, 0]
    t = np.asarray(chain.fractions, dtype=x.dtype)[None, :, None]
    off = np.abs(x - (x[:, :1] + t * span[:, None])).max(axis=(1, 2))
    return bool(np.all(off <= STRAIGHT_TOL * np.hypot(span[:, 0], span[:, 1])))
