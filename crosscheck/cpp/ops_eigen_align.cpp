// Eigen's rotation.align, in a translation unit of its own: FromTwoVectors instantiates JacobiSVD
// (for antiparallel inputs), half the Eigen mapping's compile time; apart, the two build in parallel
#include "eigen_edge.hpp"

namespace cg {

// FromTwoVectors ("the two input vectors do not have to be normalized"), then toRotationMatrix
OpFn eigen_rotation_align() {
    return both([](const Inputs& I, auto d) {
        using T = decltype(d);
        return eig::out(eig::Q<T>::FromTwoVectors(eig::vec3<T>(I, "a"), eig::vec3<T>(I, "b")).toRotationMatrix());
    });
}

}  // namespace cg
