// What check.cpp (the judge) and the library mappings (ops_eigen.cpp, ops_glm.cpp, the planted
// variants in tests/targets/cpp_planted.cpp) share: a test's inputs, an op's answer, the tables.
//
// An op takes the test's inputs in the spec's conventions (quaternions [w, x, y, z], matrices as
// nested row-major lists for column vectors, radians; here flattened, row-major) and the group's
// dtype, and answers in the same conventions, flattened. Everything a library does otherwise is
// converted inside the op, and nowhere else.
#pragma once

#include <cfloat>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

// float32 groups are computed in float: an evaluation method that keeps floats in wider registers
// (x87) would answer other numbers than the float code the library users run, so refuse to build
#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "cgconform's C++ consumer needs FLT_EVAL_METHOD == 0 (SSE2 on x86-64, or any IEEE target without x87 excess precision)"
#endif

namespace cg {

enum class Dtype { f64, f32 };

// one input of a test: a number, a nested list of numbers (flattened, row-major) or a choice string
struct Arg {
    bool is_str = false;
    std::string s;
    std::vector<double> v;
};

struct Inputs {
    std::map<std::string, Arg> args;
    const std::vector<double>& v(const std::string& name) const { return at(name).v; }
    double x(const std::string& name) const {
        const Arg& a = at(name);
        if (a.is_str || a.v.size() != 1) throw std::runtime_error("input " + name + " is not a number");
        return a.v[0];
    }
    const std::string& s(const std::string& name) const {
        const Arg& a = at(name);
        if (!a.is_str) throw std::runtime_error("input " + name + " is not a choice");
        return a.s;
    }
    const Arg& at(const std::string& name) const {
        auto it = args.find(name);
        if (it == args.end()) throw std::runtime_error("no input named " + name);
        return it->second;
    }
};

using Out = std::vector<double>;
using OpFn = std::function<Out(const Inputs&, Dtype)>;
using OpTable = std::map<std::string, OpFn>;

// a test this mapping cannot express in the library (an Euler sequence it has no function for, a
// sequence name that is none of the 24): counted as skipped, never as passed or failed
struct Unsupported : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// one op for both dtypes: f is a generic lambda (const Inputs&, T) -> Out, called with T = double
// for float64 groups and T = float for float32 groups
template <class F>
OpFn both(F f) {
    return [f](const Inputs& I, Dtype d) -> Out { return d == Dtype::f64 ? f(I, double{}) : f(I, float{}); };
}

struct Library {
    std::string name;     // "Eigen" / "glm": the "target" of the --json output and the known file
    std::string version;  // from the headers compiled in
    OpTable ops;
};

Library eigen_library();
Library glm_library();

// a deliberately wrong mapping (tests/targets/cpp_planted.cpp, linked into build/check-planted only)
struct Plant {
    std::string name, lib, id, why;
    OpFn fn;
};
const std::vector<Plant>& plants();

// --- Euler sequences, the spec's names --------------------------------------------------------

struct Seq {
    int i, j, k;      // axes 0 = x, 1 = y, 2 = z, in the order of the name
    bool intrinsic;   // upper case: R_i(a) R_j(b) R_k(c); lower case: R_k(c) R_j(b) R_i(a)
    bool tait_bryan;  // three different axes (else proper Euler, i == k)
};

// the sequence named, or Unsupported for a name that is none of the 24 (the libraries take axes,
// not names: an unknown name has no call to make)
Seq parse_seq(const std::string& name);

// the spec's canonical ranges (outer angles in (-pi, pi], middle in [-pi/2, pi/2] Tait-Bryan or
// [0, pi] proper Euler) for an intrinsic reading R_i(a) R_j(b) R_k(c) with each angle in
// [-2 pi, 2 pi]: the same rotation, by the identities (a, b, c) = (a + pi, pi - b, c + pi)
// (Tait-Bryan) and (a + pi, -b, c + pi) (proper Euler) and turns by 2 pi. T: the dtype.
template <class T>
void canonical_euler(T& a, T& b, T& c, bool tait_bryan) {
    const T pi = T(3.14159265358979323846264338327950288L);
    const T half = T(1.57079632679489661923132169163975144L);
    auto wrap = [&](T& t) {  // (-pi, pi]: a turn by 2 pi (rounded) is the same rotation
        if (t > pi) t -= 2 * pi;
        if (t <= -pi) t += 2 * pi;
    };
    wrap(a);
    wrap(b);
    wrap(c);
    bool flip = tait_bryan ? (b > half || b < -half) : (b < 0);
    if (flip) {
        b = tait_bryan ? (b > 0 ? pi - b : -pi - b) : -b;
        a += pi;
        c += pi;
        wrap(a);
        wrap(c);
    }
}

}  // namespace cg
