// The spec's conventions <-> Eigen's, for the Eigen mapping (ops_eigen.cpp) and its planted bugs.
//
// Eigen's matrices are indexed M(row, col) for column vectors whatever their storage order, so the
// spec's row-major nested lists are read entry by entry, no transpose. Its Quaternion constructor
// takes (w, x, y, z), the spec's order, while its storage (coeffs(), Map<Quaternion>) is
// [x, y, z, w]: only the constructor and w(), x(), y(), z() are used here.
#pragma once

#include <Eigen/Geometry>  // Core, and the LU and SVD it uses (4x4 inverse, FromTwoVectors)

#include "common.hpp"

namespace cg::eig {

template <class T> using V2 = Eigen::Matrix<T, 2, 1>;
template <class T> using V3 = Eigen::Matrix<T, 3, 1>;
template <class T> using V4 = Eigen::Matrix<T, 4, 1>;
template <class T> using M3 = Eigen::Matrix<T, 3, 3>;
template <class T> using M4 = Eigen::Matrix<T, 4, 4>;
template <class T> using Q = Eigen::Quaternion<T>;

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

// the spec's [w, x, y, z] through the (w, x, y, z) constructor
template <class T>
Q<T> quat(const Inputs& I, const char* name) {
    const auto& v = I.v(name);
    return Q<T>(T(v.at(0)), T(v.at(1)), T(v.at(2)), T(v.at(3)));
}

// a row-major n x n input, entry (i, j) at v[i n + j]
template <class T, int N>
Eigen::Matrix<T, N, N> mat(const Inputs& I, const char* name) {
    const auto& v = I.v(name);
    if (v.size() != size_t(N * N)) throw std::runtime_error(std::string(name) + " is not a square matrix of this size");
    Eigen::Matrix<T, N, N> M;
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) M(i, j) = T(v[i * N + j]);
    return M;
}

// answers, flattened row-major
template <class Derived>
Out out(const Eigen::MatrixBase<Derived>& M) {
    Out o;
    for (Eigen::Index i = 0; i < M.rows(); i++)
        for (Eigen::Index j = 0; j < M.cols(); j++) o.push_back(double(M(i, j)));
    return o;
}

template <class T>
Out out(const Q<T>& q) { return {double(q.w()), double(q.x()), double(q.y()), double(q.z())}; }

inline Out out1(double x) { return {x}; }  // a scalar answer (a float widens exactly)

template <class T>
V3<T> unit(int axis) { return V3<T>::Unit(axis); }

}  // namespace cg::eig
