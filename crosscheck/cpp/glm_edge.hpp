// The spec's conventions <-> glm's, for the glm mapping (ops_glm.cpp) and its planted bugs.
//
// glm's matrices are column-major arrays of columns for column vectors: M[c][r] is the entry in row
// r, column c, so the spec's R[i][j] is M[j][i]. Its quaternion constructor qua(w, x, y, z) takes
// the spec's order (storage, and operator[], are [x, y, z, w]: not used here). Angles are radians
// throughout glm 0.9.9 (GLM_FORCE_RADIANS is the only mode).
#pragma once

#ifndef GLM_ENABLE_EXPERIMENTAL
#define GLM_ENABLE_EXPERIMENTAL  // the gtx extensions (euler_angles, vector_angle, quaternion, projection)
#endif
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/euler_angles.hpp>
#include <glm/gtx/projection.hpp>
#include <glm/gtx/quaternion.hpp>
#include <glm/gtx/vector_angle.hpp>

#include "common.hpp"

// the spec's projection and view IDs are OpenGL's: right-handed, depth in [-1, 1]; glm's unsuffixed
// perspective, frustum, ortho and lookAt are these only in its default configuration
static_assert(GLM_CONFIG_CLIP_CONTROL == GLM_CLIP_CONTROL_RH_NO, "glm must be configured right-handed, depth [-1, 1]");

namespace cg::gl {

template <class T> using V2 = glm::vec<2, T, glm::defaultp>;
template <class T> using V3 = glm::vec<3, T, glm::defaultp>;
template <class T> using V4 = glm::vec<4, T, glm::defaultp>;
template <class T> using M2 = glm::mat<2, 2, T, glm::defaultp>;
template <class T> using M3 = glm::mat<3, 3, T, glm::defaultp>;
template <class T> using M4 = glm::mat<4, 4, T, glm::defaultp>;
template <class T> using Q = glm::qua<T, glm::defaultp>;

// an input of the group's dtype: float32 inputs are floats written as doubles, so the cast is exact
template <class T>
T scalar(const Inputs& I, const char* name) { return T(I.x(name)); }

template <class T>
V3<T> vec3(const Inputs& I, const char* name) {
    const auto& v = I.v(name);
    return V3<T>(T(v.at(0)), T(v.at(1)), T(v.at(2)));
}

template <class T>
V4<T> vec4(const Inputs& I, const char* name) {
    const auto& v = I.v(name);
    return V4<T>(T(v.at(0)), T(v.at(1)), T(v.at(2)), T(v.at(3)));
}

// the spec's [w, x, y, z] through the qua(w, x, y, z) constructor
template <class T>
Q<T> quat(const Inputs& I, const char* name) {
    const auto& v = I.v(name);
    return Q<T>(T(v.at(0)), T(v.at(1)), T(v.at(2)), T(v.at(3)));
}

// a row-major n x n input (entry (i, j) at v[i n + j]) as glm's M[j][i]
template <int N, class T>
glm::mat<N, N, T, glm::defaultp> mat(const Inputs& I, const char* name) {
    const auto& v = I.v(name);
    if (v.size() != size_t(N * N)) throw std::runtime_error(std::string(name) + " is not a square matrix of this size");
    glm::mat<N, N, T, glm::defaultp> M(T(0));
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) M[j][i] = T(v[i * N + j]);
    return M;
}

// answers, flattened row-major: entry (i, j) is M[j][i]; `n` < N takes the top-left n x n block
template <int N, class T>
Out out(const glm::mat<N, N, T, glm::defaultp>& M, int n = N) {
    Out o;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) o.push_back(double(M[j][i]));
    return o;
}

template <int L, class T>
Out out(const glm::vec<L, T, glm::defaultp>& v) {
    Out o;
    for (int i = 0; i < L; i++) o.push_back(double(v[i]));
    return o;
}

template <class T>
Out out(const Q<T>& q) { return {double(q.w), double(q.x), double(q.y), double(q.z)}; }

inline Out out1(double x) { return {x}; }  // a scalar answer (a float widens exactly)

}  // namespace cg::gl
