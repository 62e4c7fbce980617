// Eigen 3.4 mapped to the spec's IDs. Every entry takes the spec's inputs and answers in the spec's
// conventions (eigen_edge.hpp converts); each uses the Eigen call a user would make, templated on
// double (float64 groups) and float (float32 groups).
#include <cmath>

#include "eigen_edge.hpp"

namespace cg {

OpFn eigen_rotation_align();

namespace {

using namespace eig;

// Euler angles -> rotation, by the product of AngleAxis factors that Eigen's documentation of
// eulerAngles gives (m = AngleAxis(ea[0], UnitZ()) * AngleAxis(ea[1], UnitX()) * ...): intrinsic
// 'XYZ'(a, b, c) = R_x(a) R_y(b) R_z(c); extrinsic 'xyz'(a, b, c) = R_z(c) R_y(b) R_x(a)
template <class T>
Q<T> euler_product(const Inputs& I) {
    Seq s = parse_seq(I.s("seq"));
    const auto& v = I.v("angles");
    T a = T(v.at(0)), b = T(v.at(1)), c = T(v.at(2));
    using AA = Eigen::AngleAxis<T>;
    if (s.intrinsic) return AA(a, unit<T>(s.i)) * AA(b, unit<T>(s.j)) * AA(c, unit<T>(s.k));
    return AA(c, unit<T>(s.k)) * AA(b, unit<T>(s.j)) * AA(a, unit<T>(s.i));
}

// rotation -> Euler angles by MatrixBase::eulerAngles(a0, a1, a2): R = R_a0(e0) R_a1(e1) R_a2(e2),
// e in its documented ranges [0, pi] x [-pi, pi] x [-pi, pi], converted to the spec's canonical ones
// (canonical_euler: the same rotation). Extrinsic 'ijk'(a, b, c) = R_k(c) R_j(b) R_i(a) is
// eulerAngles(k, j, i) read backwards.
template <class T>
Out euler_angles(const M3<T>& R, const std::string& name) {
    Seq s = parse_seq(name);
    V3<T> e = s.intrinsic ? R.eulerAngles(s.i, s.j, s.k) : R.eulerAngles(s.k, s.j, s.i);
    T x = e[0], y = e[1], z = e[2];
    canonical_euler(x, y, z, s.tait_bryan);
    if (s.intrinsic) return {double(x), double(y), double(z)};
    return {double(z), double(y), double(x)};
}

// AngleAxis as the spec's [theta, a]: Eigen's angle from a quaternion is 2 atan2(|v|, |w|), in
// [0, pi], and its axis e_x at v = 0: the spec's conventions, nothing to convert
template <class T>
Out axis_angle(const Eigen::AngleAxis<T>& aa) {
    return {double(aa.angle()), double(aa.axis()[0]), double(aa.axis()[1]), double(aa.axis()[2])};
}

template <class T>
Out affine4(const Eigen::Transform<T, 3, Eigen::Affine>& X) { return out(X.matrix()); }

OpTable table() {
    OpTable t;
    // --- vectors
    t["euclid.dot"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1(vec3<T>(I, "P").dot(vec3<T>(I, "Q"))); });
    t["euclid.cross"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(vec3<T>(I, "P").cross(vec3<T>(I, "Q"))); });
    t["euclid.norm"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1(vec3<T>(I, "P").norm()); });
    t["euclid.distance"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1((vec3<T>(I, "B") - vec3<T>(I, "A")).norm()); });
    t["euclid.normalize"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(vec3<T>(I, "P").normalized()); });
    t["affine.point_difference"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(vec3<T>(I, "B") - vec3<T>(I, "A"))); });
    t["affine.point_plus_vector"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(vec3<T>(I, "A") + vec3<T>(I, "P"))); });
    t["affine.vector_sum"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(vec3<T>(I, "P") + vec3<T>(I, "Q"))); });
    t["affine.scalar_multiple"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(scalar<T>(I, "a") * vec3<T>(I, "P"))); });
    // Hyperplane(n, e) (n "assumed to be normalized") and its signedDistance n . Q + offset, offset = -n . e
    t["plane.point_distance"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out1(Eigen::Hyperplane<T, 3>(vec3<T>(I, "n"), vec3<T>(I, "B")).signedDistance(vec3<T>(I, "Q")));
    });
    // ParametrizedLine(origin, direction) (direction "assumed to be normalized") and its distance
    t["line.point_distance"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out1(Eigen::ParametrizedLine<T, 3>(vec3<T>(I, "B"), vec3<T>(I, "w")).distance(vec3<T>(I, "Q")));
    });

    // --- quaternions
    t["quat.mul"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(Q<T>(quat<T>(I, "p") * quat<T>(I, "q"))); });
    t["quat.conjugate"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(quat<T>(I, "q").conjugate()); });
    t["quat.inverse"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(quat<T>(I, "q").inverse()); });
    t["quat.norm"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out1(quat<T>(I, "q").norm()); });
    t["quat.to_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(quat<T>(I, "q").toRotationMatrix()); });
    t["quat.from_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(Q<T>(mat<T, 3>(I, "R"))); });
    t["quat.from_axis_angle"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(Q<T>(Eigen::AngleAxis<T>(scalar<T>(I, "angle"), vec3<T>(I, "axis"))));
    });
    t["quat.to_axis_angle"] = both([](const Inputs& I, auto d) { using T = decltype(d); return axis_angle(Eigen::AngleAxis<T>(quat<T>(I, "q"))); });
    // q * v: Eigen's _transformVector (v + 2w (u x v) + 2 u x (u x v) in its own grouping)
    t["quat.rotate"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V3<T>(quat<T>(I, "q") * vec3<T>(I, "v"))); });
    // q1.slerp(u, q2): takes the shorter arc itself (scale1 = -scale1 where q1 . q2 < 0)
    t["quat.slerp"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(quat<T>(I, "q1").slerp(scalar<T>(I, "u"), quat<T>(I, "q2")));
    });
    t["rotation.align"] = eigen_rotation_align();  // ops_eigen_align.cpp

    // --- axis-angle and rotations
    t["axis_angle.to_matrix"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return out(Eigen::AngleAxis<T>(scalar<T>(I, "angle"), vec3<T>(I, "axis")).toRotationMatrix());
    });
    // AngleAxis(Matrix3): Eigen goes through Quaternion(R), then as AngleAxis(q)
    t["axis_angle.from_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return axis_angle(Eigen::AngleAxis<T>(mat<T, 3>(I, "R"))); });
    for (int ax = 0; ax < 3; ax++) {
        std::string n(1, char('x' + ax));
        t["rotation." + n] = both([ax](const Inputs& I, auto d) {
            using T = decltype(d);
            return out(Eigen::AngleAxis<T>(scalar<T>(I, "angle"), unit<T>(ax)).toRotationMatrix());
        });
        t["transform.rotate_" + n] = both([ax](const Inputs& I, auto d) {
            using T = decltype(d);
            return affine4(Eigen::Transform<T, 3, Eigen::Affine>(Eigen::AngleAxis<T>(scalar<T>(I, "angle"), unit<T>(ax))));
        });
    }
    t["rotation.2d"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(Eigen::Rotation2D<T>(scalar<T>(I, "angle")).toRotationMatrix()); });

    // --- Euler angles (all 24 sequences)
    t["euler.to_quat"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(euler_product<T>(I)); });
    t["euler.to_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(euler_product<T>(I).toRotationMatrix()); });
    t["euler.from_matrix"] = both([](const Inputs& I, auto d) { using T = decltype(d); return euler_angles<T>(mat<T, 3>(I, "R"), I.s("seq")); });
    // Eigen has no quaternion -> Euler: through toRotationMatrix, as its users do
    t["euler.from_quat"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return euler_angles<T>(quat<T>(I, "q").toRotationMatrix(), I.s("seq"));
    });

    // --- 4x4 transforms
    t["transform.translation"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return affine4(Eigen::Transform<T, 3, Eigen::Affine>(Eigen::Translation<T, 3>(vec3<T>(I, "t"))));
    });
    t["transform.scale"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return affine4(Eigen::Transform<T, 3, Eigen::Affine>(Eigen::Scaling(vec3<T>(I, "s"))));
    });
    // T(t) R S(s) as Eigen's geometry tutorial composes it: Translation * linear * Scaling
    t["transform.instance"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        Eigen::Transform<T, 3, Eigen::Affine> X = Eigen::Translation<T, 3>(vec3<T>(I, "t")) * mat<T, 3>(I, "R") * Eigen::Scaling(vec3<T>(I, "s"));
        return affine4(X);
    });
    t["transform.compose"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(M4<T>(mat<T, 4>(I, "A") * mat<T, 4>(I, "B"))); });
    t["transform.apply"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(V4<T>(mat<T, 4>(I, "M") * vec4<T>(I, "P"))); });
    // Matrix4::inverse(): Eigen's cofactor formula for 4x4 (compute_inverse_size4, SSE for float and double)
    t["transform.invert"] = both([](const Inputs& I, auto d) { using T = decltype(d); return out(M4<T>(mat<T, 4>(I, "M").inverse())); });
    // an Isometry transform's inverse(): [R^T, -R^T t] (Transform::inverse with its Mode, Isometry)
    t["transform.rigid_inverse"] = both([](const Inputs& I, auto d) {
        using T = decltype(d);
        Eigen::Transform<T, 3, Eigen::Isometry> X(mat<T, 4>(I, "M"));
        return out(X.inverse().matrix());
    });
    return t;
}

}  // namespace

Library eigen_library() {
    return {"Eigen",
            std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION),
            table()};
}

}  // namespace cg
