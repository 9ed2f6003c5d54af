"""Errors of the analytic model: poses the machine cannot take."""


class PoseError(ValueError):
    """A pose the model cannot evaluate (base class)."""


class UnreachablePoseError(PoseError):
    """A chain cannot reach the pose: the bar is too short or the carriage is off its rod."""

    def __init__(self, message: str, chain: int, shortfall: float):
        super().__init__(message)
        self.chain = chain
        self.shortfall = shortfall


class SingularPoseError(PoseError):
    """The force matrix A (Eq. 8) is singular or near-singular at the pose."""

    def __init__(self, message: str, condition_number: float):
        super().__init__(message)
        self.condition_number = condition_number
