"""A leg whose bar starts on a slider (PRR, PUS), written independently of analytic.loaded for the
loaded-stiffness tests: the slider's position at equilibrium for a platform point A."""
from __future__ import annotations

import numpy as np


def slider_position(A, J0, rail, L0, s_rest, s_bar, s_drive) -> float:
    """s minimizing (s - s_rest)^2 / (2 s_drive) + (|A - J0 - s rail| - L0)^2 / (2 s_bar) (Newton
    to rounding; 0 for a rigid drive)."""
    if s_drive == 0:
        return 0.0
    s = 0.0
    for _ in range(60):
        v = A - J0 - s * rail
        L = np.linalg.norm(v)
        e = v / L
        g = (s - s_rest) / s_drive - (L - L0) / s_bar * (e @ rail)
        h = 1 / s_drive + (e @ rail) ** 2 / s_bar + (L - L0) / s_bar / L * (1 - (e @ rail) ** 2)
        s -= g / h
        if abs(g / h) < 1e-17:
            break
    return s


def prestress(A0, J0, rail, length: float, F0: float, s_bar: float, s_drive: float) -> tuple[float, float]:
    """(L0, s_rest): the bar's rest length and the drive's rest position that make the leg carry
    the tension F0 with its slider at s = 0 (J0) and the platform point at A0."""
    e0 = (A0 - J0) / np.linalg.norm(A0 - J0)
    return length - F0 * s_bar, -F0 * (e0 @ rail) * s_drive
