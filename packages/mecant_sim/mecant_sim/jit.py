"""``njit``: numba's compiler for the simulator's per-step kernels, or the plain function without numba.

The kernels are scalar code over arrays; compiled (``fastmath`` off, so the
arithmetic is IEEE double as in Python) they give the same numbers as the
plain Python they are written in, several times faster.
"""
from __future__ import annotations

__all__ = ['njit']


def njit(fn):
    """``fn`` compiled by numba (cached on disk), or ``fn`` itself where numba is missing."""
    try:
        import numba
    except ImportError:  # pragma: no cover - plain Python: same results, ~10x slower
        return fn
    return numba.njit(cache=True, fastmath=False)(fn)
