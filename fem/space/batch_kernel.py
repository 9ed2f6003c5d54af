"""The space elements of the generated batch assembly (:func:`fem.batch_kernel.compile_kernel`,
shared with the plane: constraint rows, code generation with the structural zeros folded away).

A segment (a straight chain, :mod:`fem.space.batch`) deforms by delta = M (u_i, u_j) in its own
axes, 6 components (the cantilever tip's u, v, w, rx, ry, rz relative to the clamped node i):

    delta_t = R (t_j - t_i) + L (0, -R_z . theta_i, R_y . theta_i),   delta_r = R (theta_j - theta_i)

(R the rows x, y, z of its local axes in global components, as ``r{c}_{a}{b}``; L its length
``L_{c}``), with the 6 x 6 cantilever stiffness ``k{c}_{rs}`` of
:func:`fem.space.element.cantilever_stiffness`, whose structural nonzeros are SEGMENT_PATTERN.
A spring between distinct nodes acts along their line d (``d{s}_0..2``): one component
d . (t_j - t_i); any other link deforms by u_j - u_i (or u_i, to the ground) with its 6 x 6
``l{s}_{rs}``.
"""
from __future__ import annotations

from ..batch_kernel import ElementSpec, _Expr, _mul

SEGMENT_PATTERN = ((0, 0), (1, 1), (1, 5), (2, 2), (2, 4), (3, 3), (4, 4), (5, 5))
"""The entries (r <= s) of a segment's cantilever stiffness that are not structurally zero."""


def _neg(x: _Expr) -> _Expr:
    return _mul(_Expr(-1.0), x)


def _stiffness(stem: str, pattern, size: int) -> list[list[_Expr]]:
    nonzero = {(min(r, s), max(r, s)) for r, s in pattern}
    return [[_Expr(text=f'stiff["{stem}_{min(r, s)}{max(r, s)}"]') if (min(r, s), max(r, s)) in nonzero
             else _Expr(0.0) for s in range(size)] for r in range(size)]


def segment_geo(c: int) -> tuple[str, ...]:
    return tuple(f"r{c}_{a}{b}" for a in range(3) for b in range(3)) + (f"L_{c}",)


def segment_map(el: ElementSpec):
    c = el.index
    R = [[_Expr(text=f"r{c}_{a}{b}") for b in range(3)] for a in range(3)]
    L, zero = _Expr(text=f"L_{c}"), _Expr(0.0)
    M = []
    for a in range(3):
        lever = [zero] * 3 if a == 0 else [_mul(L, R[2][b]) for b in range(3)] if a == 1 else \
            [_mul(L, R[1][b]) for b in range(3)]
        lever = [_neg(x) for x in lever] if a == 1 else lever
        M.append([_neg(R[a][b]) for b in range(3)] + lever + [R[a][b] for b in range(3)] + [zero] * 3)
    for a in range(3):
        M.append([zero] * 3 + [_neg(R[a][b]) for b in range(3)] + [zero] * 3 + [R[a][b] for b in range(3)])
    return M, _stiffness(f"k{c}", SEGMENT_PATTERN, 6)


def axial_geo(s: int) -> tuple[str, ...]:
    return tuple(f"d{s}_{b}" for b in range(3))


def axial_map(el: ElementSpec):
    d = [_Expr(text=f"d{el.index}_{b}") for b in range(3)]
    zero = _Expr(0.0)
    return [[_neg(x) for x in d] + [zero] * 3 + d + [zero] * 3], [[_Expr(text=f'stiff["s{el.index}"]')]]


def link_map(el: ElementSpec):
    n = len(el.dofs)
    M = [[_Expr(1.0 if q == r + n - 6 else -1.0 if n == 12 and q == r else 0.0) for q in range(n)] for r in range(6)]
    return M, _stiffness(f"l{el.index}", el.pattern, 6)


MAPS = {"segment": segment_map, "axial3": axial_map, "link6": link_map}
"""The space kinds for :func:`fem.batch_kernel.compile_kernel`'s ``maps``."""
