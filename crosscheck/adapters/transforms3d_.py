"""transforms3d (quaternions, axangles, euler modules): one rotation at a time, float64 (math.*).

Conventions (module docstrings): quaternions [w, x, y, z], Hamilton product; matrices apply to
column vectors; axis-angle as (axis vector, angle) pairs; Euler axes strings from Gohlke's
transformations.py: 's' static (extrinsic) / 'r' rotating (intrinsic) followed by the axes in the
order the angles are given. Checked numerically against scipy: 'sxyz' == scipy 'xyz' and 'rzyx' ==
scipy 'ZYX' (the letters are NOT reversed: 'r' + the scipy name in lower case)."""
from __future__ import annotations

import importlib

from cgconform.crosscheck.adapters import Adapter, lookup, per_item, theta_axis
from cgconform.properties.target import Unsupported


def _axes(seq):
    """scipy-style name -> transforms3d axes string; any one-case string is passed on (the library
    judges it: an unknown one is a KeyError there). Mixed case has no transforms3d spelling."""
    s = str(seq)
    if s and s.islower():
        return "s" + s
    if s and s.isupper():
        return "r" + s.lower()
    raise Unsupported(f"transforms3d has no spelling for {seq!r}")


class Transforms3d(Adapter):
    name = "transforms3d"
    library = "transforms3d"
    distribution = "transforms3d"
    docs = "https://matthew-brett.github.io/transforms3d/reference/index.html"
    dtypes = ("float64",)  # math.sin/cos and np.float64 arrays throughout
    conventions = {
        "quaternion": "[w, x, y, z], Hamilton product (qmult)",
        "matrices": "column vectors (p' = M p), active, right-handed",
        "axis-angle": "(axis, angle); quat2axangle gives theta = 2 acos(w) in [0, 2 pi]",
        "euler": "'s'+axes static = extrinsic = scipy lower case; 'r'+axes rotating = intrinsic = "
                 "scipy upper case (same letter order)",
        "units": "radians",
        "bad input": "quat2mat accepts non-unit q (divides by |q|^2; |q|^2 < eps gives I); "
                     "quat2axangle normalises; axangle2mat/axangle2quat normalise the axis by "
                     "default (is_normalized=False); rotate_vector assumes unit q "
                     "(is_normalized=True); mat2quat takes the nearest quaternion (eigenvector of "
                     "Bar-Itzhack's K); mat2axangle raises ValueError without an eigenvalue 1 "
                     "(unit_thresh=1e-5); mat2euler checks nothing",
        "float dtype": "float64 only",
    }
    _REF = "https://matthew-brett.github.io/transforms3d/reference/transforms3d."
    Q_DOC = _REF + "quaternions.html"
    A_DOC = _REF + "axangles.html"
    # the policy laws, as documented (Q_DOC): quat2mat "allows quaternions that have not been normalized",
    # quat2axangle likewise; mat2quat takes the quaternion of the closest rotation (Bar-Itzhack's K, its
    # maximum eigenvector: the polar factor). rotate_vector (is_normalized=True) and quat2euler document none
    bad_input_policy = {"quat.to_matrix": "normalises", "quat.to_axis_angle": "normalises",
                        "quat.from_matrix": "projects"}
    documented = {
        "quat.to_matrix:rejects": Q_DOC + "#quat2mat",  # "allows quaternions that have not been normalized"
        "quat.rotate:rejects": Q_DOC + "#rotate-vector",  # is_normalized=True: "assume q is normalized"
        "quat.from_matrix:rejects": Q_DOC + "#mat2quat",  # "closest quaternion to input matrix"
        "axis_angle.to_matrix:rejects": A_DOC + "#axangle2mat",  # is_normalized=False: axis normalised
        "axis_angle.from_matrix:rejects": A_DOC + "#mat2axangle",  # unit_thresh=1e-5 tolerance
        "euler.from_quat:rejects": Q_DOC + "#quat2mat",  # quat2euler = mat2euler(quat2mat(q))
        "quat.to_axis_angle:rejects": Q_DOC + "#quat2axangle",  # "allows for quaternions that have not been normalized"
    }

    def __init__(self):
        super().__init__()
        self.quaternions = importlib.import_module("transforms3d.quaternions")
        self.axangles = importlib.import_module("transforms3d.axangles")
        self.euler = importlib.import_module("transforms3d.euler")

    def ops(self):
        Q, A, E = self.quaternions, self.axangles, self.euler
        ops = {}

        op = per_item  # one item at a time; per_item answers in the inputs' dtype already

        quat2mat = lookup(Q, "quat2mat")
        mat2quat = lookup(Q, "mat2quat")
        qmult = lookup(Q, "qmult")
        qconj = lookup(Q, "qconjugate")
        qinv = lookup(Q, "qinverse")
        qnorm = lookup(Q, "qnorm")
        rotv = lookup(Q, "rotate_vector")
        aa2q = lookup(Q, "axangle2quat")
        q2aa = lookup(Q, "quat2axangle")
        aa2m = lookup(A, "axangle2mat")
        m2aa = lookup(A, "mat2axangle")

        if quat2mat:
            ops["quat.to_matrix"] = op(lambda q: quat2mat(q), {"q": (4,)}, (3, 3))
        if mat2quat:
            ops["quat.from_matrix"] = op(lambda R: mat2quat(R), {"R": (3, 3)}, (4,))
        if qmult:
            ops["quat.mul"] = op(lambda p, q: qmult(p, q), {"p": (4,), "q": (4,)}, (4,))
        if qconj:
            ops["quat.conjugate"] = op(lambda q: qconj(q), {"q": (4,)}, (4,))
        if qinv:
            ops["quat.inverse"] = op(lambda q: qinv(q), {"q": (4,)}, (4,))
        if qnorm:
            ops["quat.norm"] = op(lambda q: qnorm(q), {"q": (4,)}, ())
        if rotv:
            ops["quat.rotate"] = op(lambda q, v: rotv(v, q), {"q": (4,), "v": (3,)}, (3,))
        if aa2q:
            ops["quat.from_axis_angle"] = op(lambda axis, angle: aa2q(axis, float(angle)),
                                             {"axis": (3,), "angle": ()}, (4,))
        if q2aa:
            def q_to_aa(q):
                axis, theta = q2aa(q)
                return theta_axis(theta, axis)
            ops["quat.to_axis_angle"] = op(q_to_aa, {"q": (4,)}, (4,))
        if aa2m:
            ops["axis_angle.to_matrix"] = op(lambda axis, angle: aa2m(axis, float(angle)),
                                             {"axis": (3,), "angle": ()}, (3, 3))
        if m2aa:
            def m_to_aa(R):
                axis, theta = m2aa(R)
                return theta_axis(theta, axis)
            ops["axis_angle.from_matrix"] = op(m_to_aa, {"R": (3, 3)}, (4,))

        e2m = lookup(E, "euler2mat")
        m2e = lookup(E, "mat2euler")
        e2q = lookup(E, "euler2quat")
        q2e = lookup(E, "quat2euler")
        if e2m:
            ops["euler.to_matrix"] = lambda angles, seq: per_item(
                lambda angles: e2m(*map(float, angles), axes=_axes(seq)), {"angles": (3,)}, (3, 3))(
                angles=angles)
        if m2e:
            ops["euler.from_matrix"] = lambda R, seq: per_item(
                lambda R: m2e(R, axes=_axes(seq)), {"R": (3, 3)}, (3,))(R=R)
        if e2q:
            ops["euler.to_quat"] = lambda angles, seq: per_item(
                lambda angles: e2q(*map(float, angles), axes=_axes(seq)), {"angles": (3,)}, (4,))(
                angles=angles)
        if q2e:
            ops["euler.from_quat"] = lambda q, seq: per_item(
                lambda q: q2e(q, axes=_axes(seq)), {"q": (4,)}, (3,))(q=q)
        return ops
