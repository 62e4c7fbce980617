// glm 0.9.9 mapped to the spec's IDs. Every entry takes the spec's inputs and answers in the spec's
// conventions (glm_edge.hpp converts); each uses the glm call a user would make, on dvec/dmat/dquat
// (float64 groups) and vec/mat/quat (float32 groups).
#include <cmath>

#include "glm_edge.hpp"

namespace cg {
namespace {

using namespace gl;

// glm's Euler functions are named by the intrinsic product they build or read: eulerAngleXYZ(t1,
// t2, t3) is "(X * Y * Z)" = R_x(t1) R_y(t2) R_z(t3), extractEulerAngleXYZ reads the same (its
// header's words); all 12 sequences have both. An extrinsic 'ijk'(a, b, c) = R_k(c) R_j(b) R_i(a)
// is the intrinsic 'KJI'(c, b, a).
template <class T> using Build = M4<T> (*)(T const&, T const&, T const&);
template <class T> using Extract = void (*)(M4<T> const&, T&, T&, T&);

template <class T>
std::pair<Build<T>, Extract<T>> euler_functions(const std::string& intrinsic) {
#define CG_EULER(S) if (intrinsic == #S) return {&glm::eulerAngle##S<T>, &glm::extractEulerAngle##S<T>};
    CG_EULER(XYZ) CG_EULER(XZY) CG_EULER(YXZ) CG_EULER(YZX) CG_EULER(ZXY) CG_EULER(ZYX)
    CG_EULER(XYX) CG_EULER(XZX) CG_EULER(YXY) CG_EULER(YZY) CG_EULER(ZXZ) CG_EULER(ZYZ)
#undef CG_EULER
    throw Unsupported("glm has no Euler functions for " + intrinsic);
}

// the intrinsic name of a sequence's product, and whether the angles are read backwards
std::pair<std::string, bool> product_of(const Seq& s) {
    std::string n = {char('X' + s.i), char('X' + s.j), char('X' + s.k)};
    if (s.intrinsic) return {n, false};
    return {std::string(n.rbegin(), n.rend()), true};
}

template <class T>
Out euler_to_matrix(const Inputs& I) {
    Seq s = parse_seq(I.s("seq"));
    auto [name, backwards] = product_of(s);
    const auto& v = I.v("angles");
    T a = T(v.at(0)), b = T(v.at(1)), c = T(v.at(2));
    M4<T> M = backwards ? euler_functions<T>(name).first(c, b, a) : euler_functions<T>(name).first(a, b, c);
    return out(M, 3);
}

// extractEulerAngle* documents no range: each of its angles is an atan2 (or minus one), in
// [-pi, pi], converted to the spec's canonical ranges by canonical_euler (the same rotation)
template <class T>
Out euler_from_matrix(const Inputs& I) {
    Seq s = parse_seq(I.s("seq"));
    auto [name, backwards] = product_of(s);
    M4<T> M(mat<3, T>(I, "R"));  // mat4(mat3): the rotation in the top-left block, 1 at (3, 3)
    T x, y, z;
    euler_functions<T>(name).second(M, x, y, z);
    canonical_euler(x, y, z, s.tait_bryan);
    if (backwards) return {double(z), double(y), double(x)};
    return {double(x), double(y), double(z)};
}

// glm::eulerAngles(q) is (pitch, yaw, roll) with roll = atan2(R_10, R_00), pitch = atan2(R_21, R_22),
// yaw = asin(-R_20) (gtc/quaternion.inl): R = R_z(roll) R_y(yaw) R_x(pitch), the spec's extrinsic
// 'xyz'(pitch, yaw, roll) = intrinsic 'ZYX'(roll, yaw, pitch). glm::quat(vec3(pitch, yaw, roll)) is
// its inverse, q_z(roll) q_y(yaw) q_x(pitch) (type_quat.inl, multiplied out). No other sequence has
// a quaternion function in glm.
bool pitch_yaw_roll(const std::string& seq, bool& backwards) {
    backwards = seq == "ZYX";
    return seq == "xyz" || seq == "ZYX";
}

OpTable table() {
    OpTable t;
    // --- vectors
    t["euclid.dot"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1(glm::dot(vec3<T>(I, "P"), vec3<T>(I, "Q"))); });
    t["euclid.cross"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::cross(vec3<T>(I, "P"), vec3<T>(I, "Q"))); });
    t["euclid.norm"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1(glm::length(vec3<T>(I, "P"))); });
    t["euclid.distance"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1(glm::distance(vec3<T>(I, "A"), vec3<T>(I, "B"))); });
    t["euclid.normalize"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::normalize(vec3<T>(I, "P"))); });
    // angle (gtx/vector_angle): "Parameters need to be normalized", so both are normalized first with
    // glm::normalize (the spec takes any nonzero length)
    t["euclid.angle"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out1(glm::angle(glm::normalize(vec3<T>(I, "P")), glm::normalize(vec3<T>(I, "Q"))));
    });
    // proj(x, Normal) (gtx/projection) = dot(x, Normal) / dot(Normal, Normal) * Normal: (A . B) B / |B|^2
    t["euclid.vector_projection"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::proj(vec3<T>(I, "A"), vec3<T>(I, "B"))); });
    t["affine.point_difference"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(vec3<T>(I, "B") - vec3<T>(I, "A"))); });
    t["affine.point_plus_vector"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(vec3<T>(I, "A") + vec3<T>(I, "P"))); });
    t["affine.vector_sum"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(vec3<T>(I, "P") + vec3<T>(I, "Q"))); });
    t["affine.scalar_multiple"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(scalar<T>(I, "a") * vec3<T>(I, "P"))); });
    // mix(x, y, a) = x (1 - a) + y a: the spec's blending form (1 - t) A + t B
    t["affine.interpolate"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::mix(vec3<T>(I, "A"), vec3<T>(I, "B"), scalar<T>(I, "t")));
    });
    // reflect(I, N) = I - 2 dot(N, I) N, "N should be normalized": the spec's v - 2 (n . v) n
    t["plane.reflect"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::reflect(vec3<T>(I, "v"), vec3<T>(I, "n"))); });

    // --- quaternions
    t["quat.mul"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(Q<T>(quat<T>(I, "p") * quat<T>(I, "q"))); });
    t["quat.conjugate"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::conjugate(quat<T>(I, "q"))); });
    t["quat.inverse"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::inverse(quat<T>(I, "q"))); });
    t["quat.norm"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1(glm::length(quat<T>(I, "q"))); });
    t["quat.to_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::mat3_cast(quat<T>(I, "q"))); });
    t["quat.from_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::quat_cast(mat<3, T>(I, "R"))); });
    t["quat.from_axis_angle"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::angleAxis(scalar<T>(I, "angle"), vec3<T>(I, "axis")));
    });
    // angle(q) is 2 acos(w) in [0, 2 pi] (2 asin |v| where |w| > cos(1/2)); the spec's angle is in
    // [0, pi]: the same rotation is (2 pi - angle, -axis), converted here. axis(q) is v / sqrt(1 - w^2),
    // or e_z where 1 - w^2 <= 0; at an angle of exactly 0 every axis is the identity, and the spec's
    // canonical one is e_x: glm's e_z there is converted (at any other angle its axis is kept).
    t["quat.to_axis_angle"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        Q<T> q = quat<T>(I, "q");
        T a = glm::angle(q);
        V3<T> ax = glm::axis(q);
        if (a > glm::pi<T>()) {
            a = T(2) * glm::pi<T>() - a;
            ax = -ax;
        }
        if (a == T(0) && ax == V3<T>(0, 0, 1)) ax = V3<T>(1, 0, 0);
        return Out{double(a), double(ax.x), double(ax.y), double(ax.z)};
    });
    // q * v: glm's v + 2 w (u x v) + 2 u x (u x v) (its own grouping)
    t["quat.rotate"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(quat<T>(I, "q") * vec3<T>(I, "v"))); });
    // slerp (ext/quaternion_common): negates q2 where the dot is negative (the shorter arc); mix
    // would not, so slerp is the spec's function
    t["quat.slerp"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::slerp(quat<T>(I, "q1"), quat<T>(I, "q2"), scalar<T>(I, "u")));
    });
    // rotation(orig, dest) (gtx/quaternion) documents both as "needs to be normalized": normalized
    // first with glm::normalize (the spec takes any length), then mat3_cast
    t["rotation.align"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::mat3_cast(glm::rotation(glm::normalize(vec3<T>(I, "a")), glm::normalize(vec3<T>(I, "b")))));
    });

    // --- axis-angle and rotations
    // rotate(mat4(1), angle, axis): Rodrigues with (1 - cos) as such (it normalizes the axis again)
    t["axis_angle.to_matrix"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::rotate(M4<T>(T(1)), scalar<T>(I, "angle"), vec3<T>(I, "axis")), 3);
    });
    for (int ax = 0; ax < 3; ax++) {
        std::string n(1, char('x' + ax));
        // eulerAngleX/Y/Z (gtx/euler_angles): the elementary rotations, 4x4 homogeneous
        auto rot = [ax](auto angle) {
            return ax == 0 ? glm::eulerAngleX(angle) : ax == 1 ? glm::eulerAngleY(angle) : glm::eulerAngleZ(angle);
        };
        t["rotation." + n] = both([rot](const Inputs& I, auto d) { using T = decltype(d); return out(rot(scalar<T>(I, "angle")), 3); });
        t["transform.rotate_" + n] = both([rot](const Inputs& I, auto d) { using T = decltype(d); return out(rot(scalar<T>(I, "angle"))); });
    }
    // orientate2 (gtx/euler_angles): the 2x2 rotation, columns (c, s) and (-s, c)
    t["rotation.2d"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::orientate2(scalar<T>(I, "angle"))); });

    // --- Euler angles
    t["euler.to_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return euler_to_matrix<T>(I); });
    t["euler.from_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return euler_from_matrix<T>(I); });
    t["euler.to_quat"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        bool back;
        parse_seq(I.s("seq"));  // Unsupported for a name that is none of the 24
        if (!pitch_yaw_roll(I.s("seq"), back)) throw Unsupported("glm::quat(eulerAngles) is the sequence xyz (ZYX) only");
        const auto& v = I.v("angles");
        V3<T> pyr = back ? V3<T>(T(v.at(2)), T(v.at(1)), T(v.at(0))) : V3<T>(T(v.at(0)), T(v.at(1)), T(v.at(2)));
        return out(Q<T>(pyr));
    });
    // eulerAngles(q) documents its angles as "pitch as x, yaw as y, roll as z" and no range: pitch and
    // roll are atan2s in [-pi, pi] (pitch 2 atan2(x, w) where both of atan2's arguments are within
    // epsilon of 0, in [-2 pi, 2 pi]), yaw an asin in [-pi/2, pi/2]: canonical_euler converts
    t["euler.from_quat"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        bool back;
        parse_seq(I.s("seq"));
        if (!pitch_yaw_roll(I.s("seq"), back)) throw Unsupported("glm::eulerAngles(q) is the sequence xyz (ZYX) only");
        V3<T> e = glm::eulerAngles(quat<T>(I, "q"));  // (pitch, yaw, roll)
        // the intrinsic reading R_z(roll) R_y(yaw) R_x(pitch)
        T z = e.z, y = e.y, x = e.x;
        canonical_euler(z, y, x, true);
        if (back) return Out{double(z), double(y), double(x)};
        return Out{double(x), double(y), double(z)};
    });

    // --- 4x4 transforms
    t["transform.translation"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::translate(M4<T>(T(1)), vec3<T>(I, "t"))); });
    t["transform.scale"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::scale(M4<T>(T(1)), vec3<T>(I, "s"))); });
    t["transform.compose"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(M4<T>(mat<4, T>(I, "A") * mat<4, T>(I, "B"))); });
    t["transform.apply"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V4<T>(mat<4, T>(I, "M") * vec4<T>(I, "P"))); });
    // inverse(mat4): cofactors over the determinant (detail/func_matrix.inl)
    t["transform.invert"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(glm::inverse(mat<4, T>(I, "M"))); });
    // transform.rigid_inverse is not mapped: glm has no closed-form rigid inverse, and affineInverse
    // (gtc/matrix_inverse) inverts the 3x3 block by cofactors, the general affine inverse, where the
    // ID's R^T block is exact

    // --- projections and views: glm's defaults are right-handed with depth [-1, 1] (asserted in
    // glm_edge.hpp), the spec's choice; the _zo IDs call the RH_ZO functions
    // lookAt documents up as a "Normalized up vector": normalized first (the spec takes any length)
    t["view.look_at"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::lookAt(vec3<T>(I, "eye"), vec3<T>(I, "target"), glm::normalize(vec3<T>(I, "up"))));
    });
    t["view.perspective"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::perspective(scalar<T>(I, "fovy"), scalar<T>(I, "aspect"), scalar<T>(I, "near"), scalar<T>(I, "far")));
    });
    t["view.frustum"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::frustum(scalar<T>(I, "left"), scalar<T>(I, "right"), scalar<T>(I, "bottom"), scalar<T>(I, "top"),
                                scalar<T>(I, "near"), scalar<T>(I, "far")));
    });
    t["view.frustum_zo"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::frustumRH_ZO(scalar<T>(I, "left"), scalar<T>(I, "right"), scalar<T>(I, "bottom"), scalar<T>(I, "top"),
                                     scalar<T>(I, "near"), scalar<T>(I, "far")));
    });
    t["view.ortho"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::ortho(scalar<T>(I, "left"), scalar<T>(I, "right"), scalar<T>(I, "bottom"), scalar<T>(I, "top"),
                              scalar<T>(I, "near"), scalar<T>(I, "far")));
    });
    t["view.ortho_zo"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(glm::orthoRH_ZO(scalar<T>(I, "left"), scalar<T>(I, "right"), scalar<T>(I, "bottom"), scalar<T>(I, "top"),
                                   scalar<T>(I, "near"), scalar<T>(I, "far")));
    });
    // project(obj, model, proj, viewport) with identity model and projection maps NDC to window
    // coordinates: (ndc / 1) * 0.5 + 0.5, then x * width + x0, y * height + y0, depth in [0, 1]
    t["view.viewport"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        V4<T> vp(scalar<T>(I, "x"), scalar<T>(I, "y"), scalar<T>(I, "width"), scalar<T>(I, "height"));
        return out(glm::project(vec3<T>(I, "ndc"), M4<T>(T(1)), M4<T>(T(1)), vp));
    });
    return t;
}

}  // namespace

Library glm_library() {
    return {"glm",
            std::to_string(GLM_VERSION_MAJOR) + "." + std::to_string(GLM_VERSION_MINOR) + "." + std::to_string(GLM_VERSION_PATCH) +
                "." + std::to_string(GLM_VERSION_REVISION),
            table()};
}

}  // namespace cg
