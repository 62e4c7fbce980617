"""Targets for testing `cgconform check` itself: a user's adapter given by import path, and
targets that crash the process or hang on some input (the run must record an error with that
input and go on)."""
from __future__ import annotations

import os
import signal
import time

import numpy as np

from cgconform.properties import Target


def _norm(v):
    return np.sqrt(np.sum(np.asarray(v) ** 2, axis=-1))


class UserNorm(Target):
    """A user's own library, wrapped as the README shows: euclid.norm, right to rounding (the naive
    sum of squares, which over- and underflows: the laws say where)."""

    name = "user-norm"
    version = "0.1"
    conventions = "cgconform canonical"

    def ops(self):
        return {"euclid.norm": lambda P: _norm(P)}


class CrashOnZero(Target):
    """Dies with SIGSEGV (as a broken C extension does) when a component is zero."""

    name = "crash-on-zero"

    def ops(self):
        def norm(P):
            if np.any(np.asarray(P) == 0):
                os.kill(os.getpid(), signal.SIGSEGV)
            return _norm(P)
        return {"euclid.norm": norm, "euclid.dot": lambda P, Q: np.sum(np.asarray(P) * np.asarray(Q), axis=-1)}


class CrashOnOrigin(Target):
    """Dies with SIGSEGV on the zero vector [+0, +0, +0] only (one test in each euclid.norm accuracy
    group of the vectors): `vectors check` must name that test and judge the group's others."""

    name = "crash-on-origin"

    def ops(self):
        def norm(P):
            P = np.asarray(P)
            if P.size and np.all(P == 0) and not np.any(np.signbit(P)):
                os.kill(os.getpid(), signal.SIGSEGV)
            return _norm(P)
        return {"euclid.norm": norm}


class HangOnNegative(Target):
    """Never returns when the first component is negative."""

    name = "hang-on-negative"

    def ops(self):
        def norm(P):
            if np.asarray(P).reshape(-1)[0] < 0:
                time.sleep(3600)
            return _norm(P)
        return {"euclid.norm": norm}


def broken_factory():
    raise RuntimeError("this adapter cannot start")
