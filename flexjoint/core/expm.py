"""Matrix exponentials of small matrices, many at once, with numpy only.

:func:`expm` is the scaling-and-squaring method with the degree-13 Pade
approximant (N. J. Higham, "The scaling and squaring method for the matrix
exponential revisited", SIAM J. Matrix Anal. Appl. 26(4), 2005, Algorithm
2.3): each matrix is divided by ``2**s`` so that its 1-norm is at most
``theta_13 = 5.37``, where the approximant is exact to unit roundoff
(backward error below ``2**-53``), and the result is squared ``s`` times.
The powers of two make the scaling exact. It serves
:mod:`flexjoint.core.loop_response` (the closed loop's step response) and
:mod:`flexjoint.core.feedforward` (the twist under a polynomial torque, for moves
much shorter than a period), whose matrices are 5x5 and 10x10 and come one per
instant asked for, so the matrices are stacked along a leading axis and done together. Its browser twin is
``core/expm.js`` (one matrix at a time, the same steps).

``scipy.linalg.expm`` (Al-Mohy and Higham's refinement of the same method)
would do, but ``import flexjoint`` stays numpy-only and the tests use scipy
as the independent reference.
"""

from __future__ import annotations

import numpy as np

__all__ = ["expm"]

#: Coefficients ``b_0 .. b_13`` of the degree-13 Pade approximant of ``exp``.
_B = (64764752532480000.0, 32382376266240000.0, 7771770303897600.0, 1187353796428800.0,
      129060195264000.0, 10559470521600.0, 670442572800.0, 33522128640.0, 1323241920.0,
      40840800.0, 960960.0, 16380.0, 182.0, 1.0)
#: Largest 1-norm for which the degree-13 approximant needs no scaling.
_THETA13 = 5.371920351148152


#: Matrices done at once (bounds the temporaries: about 16 arrays of this many matrices).
_CHUNK = 2048


def expm(M):
    """``exp(M[i])`` for a stack of square matrices.

    Parameters
    ----------
    M : ndarray, shape (n, m, m)
        Finite real matrices.

    Returns
    -------
    ndarray, shape (n, m, m)
        Their exponentials. Entries overflow to ``inf`` only where the exact
        exponential leaves floating-point range; callers check.
    """
    M = np.asarray(M, dtype=float)
    if M.shape[0] > _CHUNK:
        return np.concatenate([_expm(M[i:i + _CHUNK]) for i in range(0, M.shape[0], _CHUNK)])
    return _expm(M)


def _expm(M):
    n, m = M.shape[0], M.shape[-1]
    norms = np.abs(M).sum(axis=1).max(axis=1) if n else np.zeros(0)
    with np.errstate(divide="ignore"):
        s = np.where(norms > _THETA13, np.ceil(np.log2(np.maximum(norms, _THETA13) / _THETA13)),
                     0.0).astype(int)
    X = np.ldexp(M, -s[:, None, None])
    eye = np.eye(m)
    b = _B
    X2 = X @ X
    X4 = X2 @ X2
    X6 = X4 @ X2
    U = X @ (X6 @ (b[13] * X6 + b[11] * X4 + b[9] * X2)
             + b[7] * X6 + b[5] * X4 + b[3] * X2 + b[1] * eye)
    V = (X6 @ (b[12] * X6 + b[10] * X4 + b[8] * X2)
         + b[6] * X6 + b[4] * X4 + b[2] * X2 + b[0] * eye)
    R = np.linalg.solve(V - U, V + U)
    for j in range(int(s.max()) if n else 0):
        more = s > j
        if more.all():
            R = R @ R
        else:
            R[more] = R[more] @ R[more]
    return R
