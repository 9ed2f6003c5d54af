"""An independent extended-precision model of the 2PRR-PPR machine, for the tests only.

Written from the paper's equations (Rezaei & Akbarzadeh 2013, Eq. 3-4, 8-10, 15-17, 23, 27, with
the corrections of ../shared/notes/paper.md) in mpmath at 60 significant digits, from the float
inputs taken as exact binary numbers.  It shares no code with :mod:`analytic`: the force matrix,
its inverse and the compliance are built and inverted here with mpmath's own matrices.
"""
from __future__ import annotations

import mpmath as mp

DIGITS = 60


def _law_mean_inverse(start, end):
    """Mean of 1/A over a bar whose area is linear from start to end (exact)."""
    if start == end:
        return 1 / start
    return mp.log(end / start) / (end - start)


def analytic_reference(params, pose, branch="++"):
    """(A, C, K) at one pose as mpmath matrices (60 digits).

    ``params`` is an :class:`analytic.RobotParameters` with a linear area law (its attributes are
    read as plain numbers); ``pose`` is (y, z, phi) in m, m, rad.
    """
    with mp.workdps(DIGITS):
        f = mp.mpf
        y, z, phi = (f(float(v)) for v in pose)
        a, h1, h2, h3 = f(params.a), f(params.h1), f(params.h2), f(params.h3)
        d1, d2, b1, b2 = f(params.d1), f(params.d2), f(params.b1), f(params.b2)
        c, s = mp.cos(phi), mp.sin(phi)
        A_pt = (y + h1 * c, z + h1 * s)
        B_pt = (y - h2 * c, z - h2 * s)
        C_pt = (y - h3 * s, z + h3 * c)
        yR1, yR2 = a - d1, -(a - d2)
        sign1 = 1 if branch[0] == "+" else -1
        sign2 = 1 if branch[1] == "+" else -1
        q1 = A_pt[1] + sign1 * mp.sqrt(b1**2 - (yR1 - A_pt[0]) ** 2)
        q2 = B_pt[1] + sign2 * mp.sqrt(b2**2 - (B_pt[0] - yR2) ** 2)
        uA = ((yR1 - A_pt[0]) / b1, (q1 - A_pt[1]) / b1)
        uB = ((yR2 - B_pt[0]) / b2, (q2 - B_pt[1]) / b2)

        def cross(r, u):
            return r[0] * u[1] - r[1] * u[0]

        rA = (A_pt[0] - y, A_pt[1] - z)
        rB = (B_pt[0] - y, B_pt[1] - z)
        A = mp.matrix([[-uA[0], -uB[0], -1],
                       [-uA[1], -uB[1], 0],
                       [-cross(rA, uA), -cross(rB, uB), C_pt[1] - z]])
        count = 1 if params.bar_model == "mean" else params.bar_count
        start, end = f(params.area.start), f(params.area.end)
        E = f(params.E)
        if params.bar_model == "mean":
            inv_area = 2 / (start + end)
        else:
            inv_area = _law_mean_inverse(start, end)
        s_bar = [b * inv_area / (count * E) for b in (b1, b2)]
        k_m = [(2 * mp.pi / (f(params.gear_ratio) * f(params.lead))) ** 2 * f(k) for k in params.k_tor]
        t1, t2 = (q1 - A_pt[1]) / b1, (q2 - B_pt[1]) / b2
        d = [s_bar[0] + t1**2 / k_m[0], s_bar[1] + t2**2 / k_m[1], 1 / k_m[2]]
        B = A**-1
        C = B.T * mp.diag(d) * B
        K = C**-1
        return A, C, K


def to_float_matrix(M):
    """A list of lists of floats from an mpmath matrix."""
    return [[float(M[i, j]) for j in range(M.cols)] for i in range(M.rows)]
