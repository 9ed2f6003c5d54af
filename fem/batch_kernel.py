"""The reduced stiffness of a batch as straight-line numpy code, generated once per topology.

For models that share a topology only the coordinates change, so everything structural is
worked out once (:func:`compile_kernel`) and the per-model work is a flat sequence of vector
operations across the models (each line of the generated code acts on arrays of length n, one
entry per model -- structure of arrays):

1. The constraints u = T u_M + g are reduced symbolically: every entry of T is a polynomial in
   the rigid-link levers (the offsets between linked nodes), which are the only coordinate-
   dependent coefficients (:func:`reduce_constraints`).
2. Every element is written as a deformation map and a small stiffness: a chain of beams (a
   super-element) deforms by delta = M (u_j - rigid motion of u_i) in its own axes, 3 components,
   with stiffness k (3 x 3, the inverse of its cantilever flexibility); a spring by one
   component.  M depends on the chain's direction (e0, e1) and length L only:

       delta_axial = e0 (u_jy - u_iy) + e1 (u_jz - u_iz)
       delta_shear = -e1 (u_jy - u_iy) + e0 (u_jz - u_iz) - L theta_i
       delta_rot   = theta_j - theta_i

   so G_e = M_e T_e maps the independent DOFs to the element's deformation, and
   K_r = sum_e G_e^T k_e G_e.
3. The code is generated with the structural zeros and ones folded away: the reduced system of
   the 2PRR-PPR machine (9 DOFs, 2 bars, 3 motor springs) costs a few hundred vector operations,
   whatever the number of beam elements in the bars.
4. The LDL^T factorization of K_r is generated the same way (:func:`compile_factor`): the
   structural zeros of K_r and of its fill are skipped, in a minimum-degree order with the
   condensed or loaded DOFs last; and the substitutions (:func:`compile_solve`) skip the rows
   where the loads are zero.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Poly = dict
"""A polynomial in the levers: {monomial (sorted tuple of lever ids): coefficient}."""


def _add(p: Poly, q: Poly, scale: float = 1.0) -> None:
    for mono, c in q.items():
        p[mono] = p.get(mono, 0.0) + scale * c
        if p[mono] == 0.0:
            del p[mono]


def _times_lever(q: Poly, lever: int) -> Poly:
    return {tuple(sorted(mono + (lever,))): c for mono, c in q.items()}


def reduce_constraints(n_dof: int, masters, slaves, terms, order, lever_of, g0) -> tuple[list[dict], list[Poly]]:
    """Rows of T and entries of g as polynomials in the levers.

    Parameters
    ----------
    n_dof : int                 retained DOFs
    masters : (m,) ints         the independent DOFs (column k of T is masters[k])
    slaves, terms, order        the constraint equations u[slaves[e]] = sum terms[e] (column, coefficient
                                or None for a lever) + g0[e], in dependency ``order``
    lever_of : dict             (equation, column) -> lever id of the None coefficients

    Returns
    -------
    rows : list (n_dof) of {master position: Poly}
    g : list (n_dof) of Poly
    """
    rows: list[dict] = [dict() for _ in range(n_dof)]
    g: list[Poly] = [dict() for _ in range(n_dof)]
    for k, dof in enumerate(masters):
        rows[int(dof)] = {k: {(): 1.0}}
    for eq in order:
        s = int(slaves[eq])
        row: dict = {}
        gs: Poly = {(): float(g0[eq])} if g0[eq] else {}
        for col, coeff in terms[eq]:
            source = rows[col]
            if coeff is None:
                lever = lever_of[(eq, col)]
                for k, poly in source.items():
                    _add(row.setdefault(k, {}), _times_lever(poly, lever))
                _add(gs, _times_lever(g[col], lever))
            else:
                for k, poly in source.items():
                    _add(row.setdefault(k, {}), poly, float(coeff))
                _add(gs, g[col], float(coeff))
        rows[s] = {k: p for k, p in row.items() if p}
        g[s] = gs
    return rows, g


@dataclass(frozen=True)
class Coefficient:
    """A constraint coefficient the generated code reads at run time (``geo["cf"][index]``)
    instead of folding it in as a literal (:func:`parametrize`)."""

    index: int

    def __repr__(self) -> str:
        return f"cf{self.index}"


def parametrize(rows: list[dict]) -> tuple[list[dict], tuple[float, ...]]:
    """The rows of T (:func:`reduce_constraints`) with every coefficient other than 1 and -1
    replaced by a :class:`Coefficient`, and the values replaced, in order.

    The code generated from such rows depends on the constraints' structure only: two plans whose
    constraints differ in their values alone -- the axes of a universal joint or of a prismatic
    joint in another design of the same machine -- share one generated kernel, each passing its
    own values (``geo["cf"]``).  Exact 1 and -1 (a DOF copied, a sign flipped) stay folded into
    the code, and exact zeros are absent (the polynomials hold none), so the structural zeros
    and ones are skipped as before.
    """
    values: list[float] = []
    out = []
    for row in rows:
        shaped = {}
        for col, poly in row.items():
            entry = {}
            for mono, c in poly.items():
                if c == 1.0 or c == -1.0:
                    entry[mono] = float(c)
                else:
                    entry[mono] = Coefficient(len(values))
                    values.append(float(c))
            shaped[col] = entry
        out.append(shaped)
    return out, tuple(values)


class TopologyCache:
    """The generated code of the ``size`` topologies a process planned most recently, by key
    (everything the code reads): the plane and the space batch keep theirs in one each."""

    def __init__(self, size: int):
        self.size, self._store = size, {}

    def get(self, key: str, make):
        """The entry of ``key``, made by ``make()`` where there is none (the oldest dropped
        beyond :attr:`size`); it becomes the most recent."""
        hit = self._store.pop(key, None)
        if hit is None:
            hit = make()
            while len(self._store) >= self.size:
                self._store.pop(next(iter(self._store)))
        self._store[key] = hit
        return hit

    def clear(self) -> None:
        self._store.clear()


# ------------------------------------------------------------------------------ code generation
class _Expr:
    """A value in the generated code: a constant (``const``), an array expression (``text``), or zero."""

    __slots__ = ("const", "text")

    def __init__(self, const: float | None = None, text: str | None = None):
        self.const, self.text = const, text

    @property
    def zero(self) -> bool:
        return self.text is None and not self.const


def _mul(a: _Expr, b: _Expr) -> _Expr:
    if a.zero or b.zero:
        return _Expr(0.0)
    if a.text is None and b.text is None:
        return _Expr(a.const * b.const)
    if a.text is None or b.text is None:
        c, t = (a.const, b.text) if a.text is None else (b.const, a.text)
        return _Expr(text=t if c == 1.0 else f"(-{t})" if c == -1.0 else f"({c!r} * {t})")
    return _Expr(text=f"{a.text} * {b.text}")


def _sum(items: list[_Expr]) -> _Expr:
    const = sum(e.const for e in items if e.text is None and e.const)
    texts = [e.text for e in items if e.text is not None]
    if not texts:
        return _Expr(const)
    body = " + ".join(texts)
    return _Expr(text=f"({body} + {const!r})" if const else (f"({body})" if len(texts) > 1 else body))


class _Code:
    """Lines of a generated function, with every non-trivial value bound to a fresh name."""

    def __init__(self):
        self.lines: list[str] = []
        self.count = 0

    def bind(self, expr: _Expr, stem: str = "v") -> _Expr:
        if expr.text is None or expr.text.isidentifier():
            return expr
        name = f"{stem}{self.count}"
        self.count += 1
        self.lines.append(f"    {name} = {expr.text}")
        return _Expr(text=name)


@dataclass(frozen=True)
class ElementSpec:
    """An element of the reduced assembly.

    kind : "chain" (3 components, M from e0, e1, L of chain ``index``; stiffness k{index}_rs),
           "spring" (1 component, the constant row ``row`` times k of spring ``index``) or
           "axial" (1 component along the line of the spring's two nodes, e0_s{index}, e1_s{index})
    dofs : retained DOFs of its nodes (6 for two nodes, 3 for one)
    """

    kind: str
    index: int
    dofs: tuple[int, ...]
    row: tuple[float, ...] = ()
    geo: tuple[str, ...] = ()
    """Names of the per-model geometry values the element's map reads (kinds of ``maps``)."""
    pattern: tuple[tuple[int, int], ...] = ()
    """The structurally nonzero entries (r <= s) of its stiffness (kinds of ``maps``)."""


def _chain_map(c: int) -> list[list[_Expr]]:
    e0, e1, L = (_Expr(text=f"e0_{c}"), _Expr(text=f"e1_{c}"), _Expr(text=f"L_{c}"))
    neg = lambda x: _mul(_Expr(-1.0), x)  # noqa: E731
    zero, one, minus = _Expr(0.0), _Expr(1.0), _Expr(-1.0)
    return [[neg(e0), neg(e1), zero, e0, e1, zero],
            [e1, neg(e0), neg(L), neg(e1), e0, zero],
            [zero, zero, minus, zero, zero, one]]


def _poly_expr(poly: Poly, lever_names) -> _Expr:
    items = []
    for mono, c in poly.items():
        expr = _Expr(text=f"cf[{c.index}]") if isinstance(c, Coefficient) else _Expr(c)
        for lever in mono:
            expr = _mul(expr, _Expr(text=lever_names[lever]))
        items.append(expr)
    return _sum(items)


@dataclass(frozen=True)
class Kernel:
    """The generated assembly of a plan.

    ``function(lev, geo, stiff, n, dtype)`` takes the lever values (list of arrays), the chains'
    geometry (``geo["e0_c"]``, ``"e1_c"``, ``"L_c"``) and stiffnesses (``stiff["k3_01"]`` for
    chain 3's k[0, 1], ``stiff["s2"]`` for spring 2) and returns ``(Kr, T, G)``: the upper
    triangle of K_r as {(i, j): (n,) array} for i <= j (structural zeros absent, :func:`dense`
    fills them in), the nonzero entries of T ({(dof, column): array or float}) and of every
    element's G ({element: {(component, column): array or float}}).
    """

    source: str
    function: object
    n_master: int
    chain_full: tuple[bool, ...]
    pattern: frozenset = frozenset()
    """The entries (i, j) of K_r the code fills (both triangles); the rest are structural zeros."""


def compile_kernel(rows: list[dict], elements: list[ElementSpec], n_master: int, n_levers: int,
                   chain_full: tuple[bool, ...], maps: dict | None = None) -> Kernel:
    """Generate the assembly code of a plan (see the module docstring).

    ``chain_full[c]``: chain c's stiffness is a full 3 x 3 (a curved chain); a straight chain's
    axial part is uncoupled (k01 = k02 = 0), which the code then skips.  ``maps``: element kinds
    of another dimension, kind -> function(ElementSpec) -> (M, k), the deformation map (rows of
    _Expr over the element's DOFs) and its stiffness (a square of _Expr); such an element names
    the per-model geometry values its map reads in ``ElementSpec.geo`` (fem.space.batch_kernel).
    ``rows`` may hold :class:`Coefficient` s (:func:`parametrize`): the code then reads their
    values from ``geo["cf"]`` at each call.
    """
    code = _Code()
    lever_names = [f"lev[{i}]" for i in range(n_levers)]
    T: dict[tuple[int, int], _Expr] = {}
    code.lines.append("    T = {}")
    for dof, row in enumerate(rows):
        for col, poly in row.items():
            expr = code.bind(_poly_expr(poly, lever_names), "t")
            if not expr.zero:
                T[(dof, col)] = expr
                code.lines.append(f"    T[({dof}, {col})] = {expr.text if expr.text else repr(expr.const)}")
    code.lines.append("    G = {}")
    kr: dict[tuple[int, int], list[_Expr]] = {}
    for e, el in enumerate(elements):
        if el.kind == "chain":
            M = _chain_map(el.index)
            full = chain_full[el.index]
            k = [[_Expr(text=f'stiff["k{el.index}_{min(r, s)}{max(r, s)}"]')
                  if (full or (r == 0) == (s == 0)) else _Expr(0.0) for s in range(3)] for r in range(3)]
        elif el.kind == "axial":  # a spring along the line of its nodes: the chain map's first row
            e0, e1 = _Expr(text=f"e0_s{el.index}"), _Expr(text=f"e1_s{el.index}")
            neg = lambda x: _mul(_Expr(-1.0), x)  # noqa: E731
            M = [[neg(e0), neg(e1), _Expr(0.0), e0, e1, _Expr(0.0)]]
            k = [[_Expr(text=f'stiff["s{el.index}"]')]]
        elif maps and el.kind in maps:
            M, k = maps[el.kind](el)
        else:
            M = [[_Expr(v) for v in el.row]]
            k = [[_Expr(text=f'stiff["s{el.index}"]')]]
        cols = sorted({col for dof in el.dofs for (d, col) in T if d == dof})
        Ge: list[dict[int, _Expr]] = []
        code.lines.append(f"    G[{e}] = {{}}")
        for r, m_row in enumerate(M):
            g_row = {}
            for col in cols:
                expr = code.bind(_sum([_mul(m, T.get((dof, col), _Expr(0.0))) for m, dof in zip(m_row, el.dofs)]),
                                 "g")
                if not expr.zero:
                    g_row[col] = expr
                    code.lines.append(f"    G[{e}][({r}, {col})] = {expr.text if expr.text else repr(expr.const)}")
            Ge.append(g_row)
        kG = []
        for r in range(len(M)):
            row = {}
            for col in cols:
                expr = code.bind(_sum([_mul(k[r][s], Ge[s][col]) for s in range(len(M)) if col in Ge[s]]), "kg")
                if not expr.zero:
                    row[col] = expr
            kG.append(row)
        for i in cols:
            for j in cols:
                if j < i:
                    continue
                terms = [_mul(Ge[r][i], kG[r][j]) for r in range(len(M)) if i in Ge[r] and j in kG[r]]
                terms = [t for t in terms if not t.zero]
                if terms:
                    kr.setdefault((i, j), []).extend(terms)
    code.lines.append("    Kr = {}")
    for (i, j), terms in sorted(kr.items()):
        expr = _sum(terms)
        value = expr.text if expr.text else f"np.full(n, {expr.const!r}, dtype=dtype)"
        code.lines.append(f"    Kr[({i}, {j})] = {value}")
    code.lines.append("    return Kr, T, G")
    parametrized = any(isinstance(c, Coefficient) for row in rows for poly in row.values() for c in poly.values())
    unpack = _unpack_geo(elements) + ('    cf = geo["cf"]\n' if parametrized else "")
    source = "def kernel(lev, geo, stiff, n, dtype):\n" + unpack + "\n".join(code.lines) + "\n"
    namespace: dict = {"np": np}
    exec(compile(source, "<fem.batch kernel>", "exec"), namespace)
    pattern = frozenset(kr) | frozenset((j, i) for i, j in kr)
    return Kernel(source, namespace["kernel"], n_master, chain_full, pattern)


def _unpack_geo(elements: list[ElementSpec]) -> str:
    chains = sorted({el.index for el in elements if el.kind == "chain"})
    axial = sorted({el.index for el in elements if el.kind == "axial"})
    space = [f'{name} = geo["{name}"]' for el in elements for name in el.geo]
    return ("".join(f'    e0_{c}, e1_{c}, L_{c} = geo["e0_{c}"], geo["e1_{c}"], geo["L_{c}"]\n' for c in chains)
            + "".join(f'    e0_s{s}, e1_s{s} = geo["e0_s{s}"], geo["e1_s{s}"]\n' for s in axial)
            + "".join(f"    {line}\n" for line in space))



# ------------------------------------------------------------------------------ factorization
def elimination_order(pattern: set[tuple[int, int]], m: int, last: tuple[int, ...] = ()) -> list[int]:
    """A fill-reducing elimination order of the master positions (minimum degree on the
    structural pattern of K_r), with the positions ``last`` eliminated last, in their order
    (condensed or loaded DOFs: their trailing block is the static condensation)."""
    adjacent = {i: set() for i in range(m)}
    for i, j in pattern:
        if i != j:
            adjacent[i].add(j)
            adjacent[j].add(i)
    tail = [int(i) for i in last]
    remaining = [i for i in range(m) if i not in tail]
    order = []
    while remaining:
        k = min(remaining, key=lambda i: (len(adjacent[i]), i))
        order.append(k)
        remaining.remove(k)
        neighbours = adjacent.pop(k)
        for i in neighbours:
            adjacent[i].discard(k)
            adjacent[i].update(neighbours - {i})
    return order + tail


@dataclass(frozen=True)
class Factor:
    """LDL^T of K_r with its structural zeros skipped, generated for one elimination order.

    ``function(K, tol)`` takes K_r as the kernel gives it (upper triangle, master positions) and
    returns ``(L, D, schur)``: L a dict {(i, j): array} of the nonzero multipliers (factor
    positions, i > j), D (m, n) the pivots
    (factor order) and the trailing block after ``stop`` pivots, (m - stop, m - stop, n), or
    None.  ``order[p]`` is the master position eliminated at step p.
    """

    source: str
    function: object
    order: tuple[int, ...]
    lower: frozenset
    stop: int | None


def compile_factor(pattern: set[tuple[int, int]], order: list[int], stop: int | None = None) -> Factor:
    """Generate the factorization of a K_r whose nonzeros (master positions, both triangles)
    are ``pattern``, eliminated in ``order`` (see :class:`Factor`).  A pivot below PIVOT_TOL of
    its own diagonal is not eliminated (multipliers 0), as in :func:`fem.stability.ldl`."""
    m = len(order)
    where = {q: p for p, q in enumerate(order)}
    nz = {(max(where[i], where[j]), min(where[i], where[j])) for i, j in pattern}
    nz |= {(p, p) for p in range(m)}
    lines = ["def factor(K, tol):", "    n = K[(0, 0)].shape", "    D = np.empty((%d,) + n, dtype=K[(0, 0)].dtype)" % m,
             "    L = {}"]
    entry = lambda i, j: f"K[({min(order[i], order[j])}, {max(order[i], order[j])})]"  # noqa: E731
    for i, j in sorted(nz):
        lines.append(f"    a{i}_{j} = {entry(i, j)}")
    lower = set()
    for k in range(m):
        if stop is not None and k == stop:
            s = m - k
            lines.append(f"    schur = np.zeros(({s}, {s}) + n, dtype=D.dtype)")
            for i in range(k, m):
                for j in range(k, i + 1):
                    if (i, j) in nz:
                        lines.append(f"    schur[{i - k}, {j - k}] = a{i}_{j}")
                        if i != j:
                            lines.append(f"    schur[{j - k}, {i - k}] = a{i}_{j}")
        lines.append(f"    D[{k}] = a{k}_{k}")
        col = [i for i in range(k + 1, m) if (i, k) in nz]
        if not col:
            continue
        lines.append(f"    inv = np.where(a{k}_{k} > tol * np.abs({entry(k, k)}), 1.0 / a{k}_{k}, 0.0)")
        for i in col:
            lines.append(f"    l{i}_{k} = a{i}_{k} * inv")
            lower.add((i, k))
        for i in col:
            for j in col:
                if j > i:
                    continue
                if (i, j) in nz:
                    lines.append(f"    a{i}_{j} = a{i}_{j} - l{i}_{k} * a{j}_{k}")
                else:
                    nz.add((i, j))
                    lines.append(f"    a{i}_{j} = -(l{i}_{k} * a{j}_{k})")
        for i in col:
            lines.append(f"    L[({i}, {k})] = l{i}_{k}")
    lines.append("    return L, D, %s" % ("schur" if stop is not None and stop < m else "None"))
    source = "\n".join(lines) + "\n"
    namespace: dict = {"np": np}
    exec(compile(source, "<fem.batch factor>", "exec"), namespace)
    return Factor(source, namespace["factor"], tuple(order), frozenset(lower), stop)


def compile_solve(factor: Factor, loaded: tuple[bool, ...]):
    """Generate the forward and back substitution of a :class:`Factor` for right-hand sides
    whose rows (factor order) are zero where ``loaded`` is False -- their part of the forward
    substitution is skipped.  ``function(L, D, b)`` takes b as a list (factor order) of arrays
    (c, n) or None, and returns x as a list of arrays."""
    m = len(factor.order)
    rows = {i: sorted(j for (r, j) in factor.lower if r == i) for i in range(m)}
    cols = {j: sorted(i for (i, c) in factor.lower if c == j) for j in range(m)}
    lines = ["def solve(L, D, b):"]
    live = set()
    for i in range(m):  # L y = b
        terms = [f"L[({i}, {j})] * y{j}" for j in rows[i] if j in live]
        if loaded[i]:
            lines.append(f"    y{i} = b[{i}]" + "".join(f" - {t}" for t in terms))
            live.add(i)
        elif terms:
            lines.append(f"    y{i} = -(" + " + ".join(terms) + ")")
            live.add(i)
    for i in range(m - 1, -1, -1):  # L^T x = y / D
        terms = [f"L[({j}, {i})] * x{j}" for j in cols[i]]
        head = f"y{i} / D[{i}]" if i in live else None
        if head is None and not terms:
            lines.append(f"    x{i} = 0.0 * D[{i}]")
            continue
        body = (head or "") + "".join(f" - {t}" for t in terms) if head else "-(" + " + ".join(terms) + ")"
        lines.append(f"    x{i} = {body}")
    lines.append("    return [%s]" % ", ".join(f"x{i}" for i in range(m)))
    source = "\n".join(lines) + "\n"
    namespace: dict = {"np": np}
    exec(compile(source, "<fem.batch solve>", "exec"), namespace)
    return namespace["solve"]


def dense(K: dict, m: int, n: int, dtype=float) -> np.ndarray:
    """The (m, m, n) array of a kernel's K_r (both triangles, structural zeros filled in)."""
    out = np.zeros((m, m, n), dtype=dtype)
    for (i, j), value in K.items():
        out[i, j] = out[j, i] = value
    return out
