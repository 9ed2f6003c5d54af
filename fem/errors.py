"""Errors of the frame solver: bad models and models that are mechanisms."""
from __future__ import annotations


class ModelError(ValueError):
    """A model that cannot be built: unknown node, zero-length element, bad section, conflicting
    constraints.  The message names the node, element or DOF."""


class MechanismError(RuntimeError):
    """The reduced stiffness matrix is singular: the model (or part of it) can move freely.

    Attributes
    ----------
    free : list of (node, dof name)
        The nodes and DOFs that take part in the zero-energy modes.
    condition : float
        Estimated condition number of the (diagonally scaled) reduced stiffness matrix.
    """

    def __init__(self, message: str, free: list[tuple[int, str]], condition: float):
        super().__init__(message)
        self.free = free
        self.condition = condition


class SolveError(RuntimeError):
    """The solve did not satisfy K u = f to working accuracy (residual in the message)."""


class IllConditionedError(RuntimeError):
    """The model is stable (no mechanism), but its stiffnesses span more than double precision
    resolves: a solve would return noise.

    Attributes
    ----------
    stiffness_ratio : float
        1 / (smallest pivot over its own diagonal) of the reduced stiffness matrix.
    dof : (node, dof name) or None
        Where the smallest pivot sits.
    """

    def __init__(self, message: str, stiffness_ratio: float, dof=None):
        super().__init__(message)
        self.stiffness_ratio = stiffness_ratio
        self.dof = dof


class StiffnessScaleError(ModelError):
    """An element or spring whose stiffness lies beyond the range the solver can multiply in
    double precision (:data:`fem.scale.STIFFNESS_RANGE`): an overflow of the stiffness scale,
    not a mechanism and not ill-conditioning.

    Attributes
    ----------
    section : str or None
        The :attr:`fem.Section.name` of the element's section (a case key path), if it has one.
    quantity : str
        "E A / L", "E I / L^3", "E I / L" or "k".
    value : float
        The stiffness, N/m or N m (inf where it overflowed).
    """

    def __init__(self, message: str, section: str | None, quantity: str, value: float):
        super().__init__(message)
        self.section = section
        self.quantity = quantity
        self.value = value


class NonlinearSolveError(SolveError):
    """A geometrically nonlinear solve (``solve_nonlinear``) that did not reach its full load: a
    limit point (the tangent stiffness lost positive definiteness) or a failure to converge.

    Attributes
    ----------
    result : NonlinearSolution
        The state at the last converged load factor, its ``status`` ("limit point" or "not
        converged"), ``load_factor`` and per-step convergence reports.
    """

    def __init__(self, message: str, result):
        super().__init__(message)
        self.result = result
