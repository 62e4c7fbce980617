# The C++ consumer of the conformance vectors: Eigen 3.4 and glm 0.9.9 (docs/cpp.md).
#
#   make -C crosscheck/cpp            build/check and build/check-planted (the planted mapping bugs)
#   make -C crosscheck/cpp headers    only check that the three Debian packages' headers are there
#
# Flags: C++17, -O2 as a release build (-DNDEBUG: the libraries' debug asserts compiled out), no
# -ffast-math, no -march (the x86-64 baseline, SSE2: the same instructions on every machine), and
# -ffp-contract=off so that no a*b+c is fused into an FMA where a target has one: the library's
# own rounding is what is judged. common.hpp refuses x87 excess precision (FLT_EVAL_METHOD != 0).
CXX = g++
CXXFLAGS = -std=c++17 -O2 -DNDEBUG -ffp-contract=off -fno-fast-math -Wall -Wextra -Wno-unused-parameter
CPPFLAGS = -isystem $(EIGEN) -I. -MMD -MP
EIGEN = /usr/include/eigen3
HEADERS = $(EIGEN)/Eigen/Geometry /usr/include/glm/glm.hpp /usr/include/nlohmann/json.hpp
PLANTED = ../../tests/targets/cpp_planted.cpp
B = build
# the judge's wide arithmetic (check.cpp): libquadmath, GCC's own (libgcc-12-dev depends on it), on x86
LDLIBS = $(if $(filter x86_64 i%86,$(shell uname -m)),-lquadmath)
COMMON = $(B)/check.o $(B)/ops_eigen.o $(B)/ops_eigen_align.o $(B)/ops_glm.o

.PHONY: all headers clean

all: $(B)/check $(B)/check-planted

headers:
	@for h in $(HEADERS); do test -f $$h || { echo "missing $$h: run \`make setup\` (apt-get install libeigen3-dev libglm-dev nlohmann-json3-dev)"; exit 1; }; done

$(B)/check: $(COMMON) $(B)/noplants.o
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

$(B)/check-planted: $(COMMON) $(B)/cpp_planted.o
	$(CXX) $(CXXFLAGS) -o $@ $^ $(LDLIBS)

$(B)/%.o: %.cpp | headers $(B)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c -o $@ $<

$(B)/cpp_planted.o: $(PLANTED) | headers $(B)
	$(CXX) $(CPPFLAGS) $(CXXFLAGS) -c -o $@ $<

$(B):
	mkdir -p $@

clean:
	rm -rf $(B)

-include $(wildcard $(B)/*.d)
