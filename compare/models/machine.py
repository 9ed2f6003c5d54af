"""What a machine is to the studies: one interface, :class:`Machine`, over the 2PRR-PPR of the
paper (``robot:``; :mod:`compare.models.paper`), every described planar machine
(``machine:``; :mod:`compare.models.described`) and every described spatial one (``machine:``
with 3D points; :mod:`compare.models.spatial`; of lower mobility, :mod:`compare.models.lower`).
:func:`machine_of` is the only place that asks
which one a case holds; the studies call the interface and never ask."""
from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

from numpy.typing import NDArray

from compare.casefiles.case import Case, FemOptions


@runtime_checkable
class Machine(Protocol):
    """A case's machine: its kinematics and conditions, its analytic and FE models, as the
    studies use them.  Poses are (n, 3) arrays of (y, z, phi) in m and rad -- (n, 2) (y, z) for a
    point platform -- and wrenches are the case's."""

    case: Case

    @property
    def n_dof(self) -> int:
        """The platform's DOF: 3 (y, z, phi), or 2 (y, z) for a point platform on two legs."""

    @property
    def length_scale(self) -> float:
        """The characteristic length (m) that puts rotations beside translations in the
        differences and the moment row beside the force rows in cond(A)."""

    @property
    def length_scale_source(self) -> str:
        """What :attr:`length_scale` is, as the reports say it."""

    @property
    def bar_model(self) -> str:
        """How the bars enter the analytic model, as the reports print it."""

    @property
    def baseline_label(self) -> str:
        """The name of the FE model as the case gives it (before any assumption is relaxed)."""

    @property
    def joints_at(self) -> str:
        """Where the assumption study's joint stiffness acts."""

    @property
    def has_beams(self) -> bool:
        """Whether the FE model has beams (a mesh to converge)."""

    @property
    def reports_serial_margin(self) -> bool:
        """Whether reports and maps give the legs' angle from their serial singularities."""

    @property
    def has_serial_singularities(self) -> bool:
        """Whether a leg has a serial singularity inside its reach (a crank and its bar aligned,
        a PRR bar normal to its rail)."""

    @property
    def slider_count(self) -> int:
        """The actuated sliders, nuts and carriages, each of which carries the carriage mass."""

    def description(self) -> dict[str, Any] | None:
        """The report's ``machine`` entry (None for the paper's machine)."""

    def joint_units(self) -> list[str]:
        """The unit of each actuated joint coordinate q ("m", "rad")."""

    def solutions(self, pose: NDArray) -> list:
        """Every branch's inverse-kinematics solution at ``pose`` that reaches it, branch order."""

    def conditions(self, poses: NDArray, reasons: bool = True) -> tuple[object, NDArray, list[str] | None]:
        """(configuration, cond(A) (n,) -- NaN out of reach, reasons (n,) -- "" where
        reachable; None unless ``reasons``)."""

    def analyze(self, poses: NDArray, detail=None):
        """The analytic model at ``poses`` on the case's branch (raises for a pose out of reach
        or singular); ``detail``: the relaxed assumptions whose closed forms it includes."""

    def closed_form(self, detail) -> bool:
        """Whether the analytic model covers the FE model with ``detail`` (assumption study)."""

    def fem_batch(self, config, options: FemOptions | None = None, **kwargs):
        """The batched FE model at the poses of ``config`` (keywords: progress, on_failure, detail;
        ``lean`` where the machine has a true ``lean_fem_batch`` attribute)."""

    def fem_single(self, config, detail=None, check: bool = False):
        """The single-model FE path (frames and solutions kept, for VTK files and figures)."""

    def iter_solutions(self, config, check: bool = False):
        """Yield each pose's :class:`fem.Solution` (one model in memory at a time)."""

    def frame(self, config, index: int = 0):
        """The static comparison's FE frame at pose ``index`` of ``config``."""

    def carriage_nodes(self, frame) -> list[tuple[int, tuple[float, float], float]]:
        """(node, direction, factor) of each actuated slider, nut or carriage of ``frame``: the
        carriage mass times factor moves along direction."""

    def force_matrix(self, config) -> NDArray:
        """A of W = A F at the poses of ``config`` (n, 3, 3): rows f_y, f_z, m_x; columns the legs."""

    def serial_margin(self, config) -> NDArray:
        """(n, legs) angle (rad) of each leg or chain from its serial singularity; NaN where it has none."""

    def serial_holes(self, phi: float) -> list[tuple[tuple[float, float], float]]:
        """The refused discs ((y, z) centre of P, radius), m, of the plane at ``phi`` that no
        sampling finds."""

    def bar_mass(self, config, bar_density: float | None, crank_density: float | None) -> NDArray:
        """(n,) kg of the bars and cranks at the poses of ``config`` (0 where no density)."""

    def column_base_z(self, detail) -> float | None:
        """The assumption study's column base height (m), where the machine has columns."""


def machine_of(case: Case) -> Machine:
    """The :class:`Machine` of ``case``: the paper's 2PRR-PPR or the described machine."""
    if case.machine is None:
        from compare.models.paper import PaperMachine

        return PaperMachine(case)
    if getattr(case.machine, "mobility", 6) < 6:  # a 3-PRS, Delta, Tricept (compare.casefiles.lower_block)
        from compare.models.lower import LowerMobilityModel

        return LowerMobilityModel(case)
    if getattr(case.machine, "n_dof", None) == 6:
        from compare.models.spatial import SpatialMachineModel

        return SpatialMachineModel(case)
    from compare.models.described import DescribedMachine

    return DescribedMachine(case)
