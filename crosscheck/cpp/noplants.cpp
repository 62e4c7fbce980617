// build/check has no planted bugs: --plant is refused (build/check-planted links
// tests/targets/cpp_planted.cpp instead of this file)
#include "common.hpp"

const std::vector<cg::Plant>& cg::plants() {
    static const std::vector<cg::Plant> none;
    return none;
}
