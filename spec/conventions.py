"""The spec's canonical conventions (docs/design.md, "Conventions"), stated once. Adapters convert to these."""

COLUMN_VECTORS = "column vectors, p' = M @ p; right-handed coordinates"
AFFINE_TYPES = "points [x, y, z] and vectors (x, y, z) are distinct types; point + point is undefined"
RADIANS = "angles in radians"
UNIT_NORMAL = "n is a unit vector: |(|n| - 1)| <= UNIT_TOL * u, never normalised silently"
ANGLE_RANGE = "the angle between two vectors lies in [0, pi]"
ACTIVE_RIGHT_HAND = ("active rotations (the point moves, the frame stays), right-hand rule: a positive "
                     "angle about x turns y towards z, about y turns z towards x, about z turns x towards y")

# How far from 1 a 'unit' vector's norm may be: normalising in floating point leaves
# |(|n| - 1)| below about (3/2 + 3/2) u for 3 components; 8 u leaves room for a few more
# operations upstream. It is a domain rule, not an accuracy tolerance.
UNIT_TOL = 8

# A unit input inside that tolerance but not exactly unit (almost every float quaternion) can be read
# as given or as q / |q|: the formula applied as written, or the rotation q stands for (what a library
# that normalises, or uses the homogeneous form R(q) / |q|^2, returns). The two answers differ by up
# to ~2 * UNIT_TOL u per component, a few times some formulas' bounds. Both are right: the accuracy
# laws accept the nearer, each within the spec's bound (properties.accuracy.measure). Inputs beyond
# the tolerance are bad input, rejected, never normalised.
UNIT_READINGS = ("a unit input within UNIT_TOL u of unit may be read as given or normalised: the answer "
                 "for either reading is right, each within the bound")

# The rule of every float argument from chapter 4 on: infinities are bad input (NaN propagates)
FINITE_RULE = "must be finite: +-inf is no coordinate, angle or factor (NaN propagates as NaN)"

# The seed's closing table ("Best Rotation Representation: choose the best representation for the
# task"), with the reason the suite's laws bear out. Every conversion is many-to-one somewhere
# (q and -q; Euler triples in gimbal lock; the axis sign at pi), so the laws compare rotations,
# never coordinates, wherever a representation is a set (properties/conversions.py).
BEST_REPRESENTATION = {
    "input": ("Euler angles, axis-angle",
              "three or four numbers a person can read and type; the laws show their costs: the gimbal "
              "lock (euler.to_matrix:gimbal_lock) and that angles do not add (the seed's interpolation "
              "example)"),
    "interpolation": ("quaternions",
                      "slerp moves at constant angular velocity along the shortest arc (quat.slerp's laws); "
                      "interpolating Euler angles or matrices does not (keyframe.matrix_lerp, the seed's "
                      "(0, 90, 0) -> (90, 45, 90) example)"),
    "composing rotations": ("quaternions, rotation matrices",
                            "the product is one Hamilton product or one matrix product "
                            "(quat.to_matrix:composition); Euler angles must go through a matrix"),
    "drawing": ("rotation matrices", "a matrix applies to every vertex with 9 multiplications (transform.apply)"),
}
