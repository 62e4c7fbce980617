// Planted bugs for crosscheck/cpp (linked into build/check-planted only, selected by --plant NAME):
// each a plausible mistake in the mapping of one spec ID to Eigen or glm, the entry replacing the
// real one. tests/test_cpp.py requires each to fail tests that the real mapping passes.
#include <array>

#include "eigen_edge.hpp"
#include "glm_edge.hpp"

namespace {

using namespace cg;

// the spec's [w, x, y, z] read through Eigen::Map<Quaternion>, whose storage is [x, y, z, w]: w is
// taken as x, x as y, ... (the constructor Quaternion(w, x, y, z) is the right reading)
Out eigen_quat_xyzw(const Inputs& I, Dtype d) {
    auto f = [&](auto tag) {
        using T = decltype(tag);
        const auto& v = I.v("q");
        std::array<T, 4> a = {T(v.at(0)), T(v.at(1)), T(v.at(2)), T(v.at(3))};
        Eigen::Map<const eig::Q<T>> q(a.data());
        return eig::out(q.toRotationMatrix());
    };
    return d == Dtype::f64 ? f(double{}) : f(float{});
}

// an extrinsic sequence passed to eulerAngles in the order of its name, as if intrinsic: the angles
// of R_i(a) R_j(b) R_k(c) where the spec's 'ijk'(a, b, c) is R_k(c) R_j(b) R_i(a)
Out eigen_euler_unreversed(const Inputs& I, Dtype d) {
    auto f = [&](auto tag) {
        using T = decltype(tag);
        Seq s = parse_seq(I.s("seq"));
        eig::V3<T> e = eig::mat<T, 3>(I, "R").eulerAngles(s.i, s.j, s.k);
        T x = e[0], y = e[1], z = e[2];
        canonical_euler(x, y, z, s.tait_bryan);
        return Out{double(x), double(y), double(z)};
    };
    return d == Dtype::f64 ? f(double{}) : f(float{});
}

// glm's mat3 read as M[row][col]: it is M[col][row], so the answer is R(q)^T, the rotation by -theta
Out glm_matrix_transposed(const Inputs& I, Dtype d) {
    auto f = [&](auto tag) {
        using T = decltype(tag);
        gl::M3<T> M = glm::mat3_cast(gl::quat<T>(I, "q"));
        Out o;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) o.push_back(double(M[i][j]));
        return o;
    };
    return d == Dtype::f64 ? f(double{}) : f(float{});
}

// fovy taken for degrees and converted (glm::radians) although the spec gives radians
Out glm_perspective_degrees(const Inputs& I, Dtype d) {
    auto f = [&](auto tag) {
        using T = decltype(tag);
        return gl::out(glm::perspective(glm::radians(gl::scalar<T>(I, "fovy")), gl::scalar<T>(I, "aspect"),
                                        gl::scalar<T>(I, "near"), gl::scalar<T>(I, "far")));
    };
    return d == Dtype::f64 ? f(double{}) : f(float{});
}

}  // namespace

const std::vector<cg::Plant>& cg::plants() {
    static const std::vector<cg::Plant> all = {
        {"eigen_quat_xyzw", "eigen", "quat.to_matrix", "Map<Quaternion> over [w, x, y, z]", eigen_quat_xyzw},
        {"eigen_euler_unreversed", "eigen", "euler.from_matrix", "extrinsic sequences not reversed", eigen_euler_unreversed},
        {"glm_matrix_transposed", "glm", "quat.to_matrix", "glm's column-major mat3 read as rows", glm_matrix_transposed},
        {"glm_perspective_degrees", "glm", "view.perspective", "fovy converted from degrees", glm_perspective_degrees},
    };
    return all;
}
