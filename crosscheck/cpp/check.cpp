// Eigen or glm against cgconform's conformance vectors (vectors/<ID>.json).
//
//   build/check --lib eigen|glm --vectors DIR [--json OUT] [--known FILE] [--id ID ...] [--record FILE]
//   build/check-planted ... --plant NAME      (the planted mapping bugs, for tests/test_cpp.py)
//
// The judging rules are those of crosscheck/vectors_judge.py (`judge`, `run_test`) and
// crosscheck/js/vectors.mjs (the JavaScript consumers'), written again here; nothing is recomputed from the spec, every
// verdict is the file's own tolerance against the library's answer. The mapping of each spec ID to
// the library is in ops_eigen.cpp / ops_glm.cpp, where all conventions are converted.
// Exit: 0 nothing fails (known deviations excepted), 1 something fails, 2 usage error, a vectors
// or known file that cannot be read, or nothing judged.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "common.hpp"

// The rules beside the componentwise tolerance (the euler-set rule's rebuilt rotation, the unit-axis
// norm, the trace rule) are formed in a wider type: quad precision (113 bits, libquadmath) where
// GCC has __float128, else long double (113 bits on aarch64, 64 on x87). The margin this leaves is
// stated at each rule.
#if defined(__SIZEOF_FLOAT128__) && (defined(__x86_64__) || defined(__i386__))
#include <quadmath.h>
using Wide = __float128;
static Wide wsin(Wide x) { return sinq(x); }
static Wide wcos(Wide x) { return cosq(x); }
static Wide wsqrt(Wide x) { return sqrtq(x); }
static Wide wasin(Wide x) { return asinq(x); }
static Wide wabs(Wide x) { return fabsq(x); }
static Wide wnint(Wide x) { return nearbyintq(x); }
static const Wide PI_W = acosq(-1);  // pi rounded to quad
#else
static_assert(LDBL_MANT_DIG >= 64, "the judge needs a long double of at least 64 significand bits");
using Wide = long double;
static Wide wsin(Wide x) { return std::sin(x); }
static Wide wcos(Wide x) { return std::cos(x); }
static Wide wsqrt(Wide x) { return std::sqrt(x); }
static Wide wasin(Wide x) { return std::asin(x); }
static Wide wabs(Wide x) { return std::fabs(x); }
static Wide wnint(Wide x) { return std::nearbyint(x); }
static const Wide PI_W = std::acos(-1.0L);
#endif

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace cg {

Seq parse_seq(const std::string& name) {
    static const char* valid[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"};
    std::string up = name;
    for (char& ch : up) ch = char(std::toupper((unsigned char)ch));
    bool upper = name == up, lower = true;
    for (char ch : name) lower = lower && !std::isupper((unsigned char)ch);
    if (std::find(std::begin(valid), std::end(valid), up) == std::end(valid) || !(upper || lower))
        throw Unsupported("no Euler sequence named '" + name + "': nothing to call");
    Seq s{up[0] - 'X', up[1] - 'X', up[2] - 'X', upper, up[0] != up[2]};
    return s;
}

}  // namespace cg

using namespace cg;

namespace {

constexpr int SCHEMA_VERSION = 2;
[[noreturn]] void usage(const std::string& msg);

// --- numbers ------------------------------------------------------------------------------------

std::string num(double x) {  // shortest round-trip, as JavaScript prints numbers
    if (std::isnan(x)) return "NaN";
    if (std::isinf(x)) return x > 0 ? "Infinity" : "-Infinity";
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::string(buf, r.ptr);
}

std::string prec3(double x) {  // toPrecision(3)
    if (!std::isfinite(x)) return num(x);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", x);
    return buf;
}

double unnum(const json& x) {
    if (x.is_number()) return x.get<double>();
    if (x.is_string()) {
        const std::string& s = x.get_ref<const std::string&>();
        if (s == "NaN") return std::numeric_limits<double>::quiet_NaN();
        if (s == "Infinity") return std::numeric_limits<double>::infinity();
        if (s == "-Infinity") return -std::numeric_limits<double>::infinity();
    }
    throw std::runtime_error("not a number: " + x.dump());
}

void flatten(const json& v, std::vector<double>& out) {
    if (v.is_array())
        for (const auto& x : v) flatten(x, out);
    else
        out.push_back(unnum(v));
}

std::vector<double> flat(const json& v) {
    std::vector<double> out;
    flatten(v, out);
    return out;
}

json jnum(double x) { return std::isfinite(x) ? json(x) : json(num(x)); }

// the flat answer in the shape of the expected value (for the report)
json nest_like(const json& shape, const std::vector<double>& have, size_t& at) {
    if (shape.is_array()) {
        json out = json::array();
        for (const auto& x : shape) out.push_back(nest_like(x, have, at));
        return out;
    }
    return at < have.size() ? jnum(have[at++]) : json(nullptr);
}

json answer_json(const std::vector<double>& have, const json& expected, const std::string& eq) {
    const json& shape = eq == "any-of" ? expected[0] : expected;
    if (!shape.is_array()) return have.size() == 1 ? jnum(have[0]) : json(nullptr);
    size_t at = 0;
    json out = nest_like(shape, have, at);
    if (at != have.size()) {  // another shape: the flat list as it is
        out = json::array();
        for (double h : have) out.push_back(jnum(h));
    }
    return out;
}

std::string show(const json& v) {  // as check.mjs's show: non-finite values as strings
    return v.dump();
}

// |h - w| <= b decided exactly (as vectors_judge's Fractions): s = fl(h - w) and the TwoSum error e
// give h - w = s + e exactly; rounding is monotonic, so |s| < b or |s| > b decides, and only
// |s| = b needs e's sign
bool within(double h, double w, double b) {
    if (!std::isfinite(h)) return h == w;
    if (std::isinf(b)) return true;
    double s = h - w;
    if (!std::isfinite(s)) return false;
    double hv = s + w, wv = s - hv;
    double e = (h - hv) + (-w - wv);
    double as = std::fabs(s);
    if (as != b) return as < b;
    return e == 0 || std::signbit(e) != std::signbit(s);
}

double ratio(double h, double w, double b) {
    if (!std::isfinite(h)) return h == w ? 0 : INFINITY;
    return std::fabs(h - w) / b;
}

// |sqrt(sum v_i^2) - 1|, the squares summed in the wide type (a double's square is exact in quad):
// far below any axisNormTolerance, which is at least u
double unit_error(const std::vector<double>& v) {
    Wide s = 0;
    for (double x : v) s += (Wide)x * (Wide)x;
    return (double)wabs((s - 1) / (wsqrt(s) + 1));
}

// --- tests --------------------------------------------------------------------------------------

struct Violation {
    std::string msg;
    double ratio;
};

struct Expected {  // one component of an exact output: a number, null (either) or another value
    enum Kind { Num, Null, Other } kind;
    double d = 0;
};

struct Test {
    int tcId = 0;
    std::string comment, result, equivalence = "none", expect;
    std::set<std::string> flags;
    json raw_inputs, expected, tolerance, toleranceFTZ;
    Inputs inputs;
    bool has_ftz = false;
    // euler-set
    std::vector<double> rotation;
    double rotationTolerance = 0;
    bool outerJudged = false;
    // unit-axis
    double axisNormTolerance = 0;
    // traceTolerance (rotation.align)
    bool has_trace = false;
    double trace = 0, traceTolerance = 0;
};

struct Group {
    std::string law, dtype;
    std::vector<Test> tests;
};

struct Doc {
    std::string file, specId;
    bool exact = false;
    std::vector<Group> groups;
};

// the file read into Docs before anything is judged: a malformed file stops the run (exit 2)
Doc read_doc(const fs::path& path, const json& d) {
    Doc doc;
    doc.file = path.filename().string();
    doc.specId = d.at("specId").get<std::string>();
    doc.exact = d.at("metric").get<std::string>() == "exact";
    std::map<std::string, std::string> kinds;
    for (const auto& a : d.at("inputs")) kinds[a.at("name").get<std::string>()] = a.at("kind").get<std::string>();
    for (const auto& g : d.at("testGroups")) {
        Group G;
        G.law = g.at("law").get<std::string>();
        G.dtype = g.at("dtype").get<std::string>();
        if (G.dtype != "float64" && G.dtype != "float32") throw std::runtime_error("dtype " + G.dtype);
        for (const auto& t : g.at("tests")) {
            Test T;
            T.tcId = t.at("tcId").get<int>();
            T.comment = t.at("comment").get<std::string>();
            for (const auto& f : t.at("flags")) T.flags.insert(f.get<std::string>());
            T.result = t.at("result").get<std::string>();
            T.raw_inputs = t.at("inputs");
            for (auto it = T.raw_inputs.begin(); it != T.raw_inputs.end(); ++it) {
                Arg a;
                auto kind = kinds.find(it.key());
                if (kind == kinds.end()) throw std::runtime_error("input " + it.key() + " is none of the file's inputs");
                const json& x = it.value();
                bool name = x.is_string() && x != "NaN" && x != "Infinity" && x != "-Infinity";
                if (kind->second == "choice" || name || x.is_boolean() || x.is_null()) {  // a choice is a name, whatever it says
                    a.is_str = true;
                    a.s = it.value().is_string() ? it.value().get<std::string>() : it.value().dump();
                } else {
                    a.v = flat(it.value());
                }
                T.inputs.args[it.key()] = a;
            }
            T.expected = t.at("expected");
            if (t.contains("equivalence")) T.equivalence = t.at("equivalence").get<std::string>();
            if (T.result == "invalid") {
                T.expect = t.at("expect").get<std::string>();
                if (T.expect != "nan" && T.expect != "raise" && T.expect != "raise-or-nan")
                    throw std::runtime_error("expect " + T.expect);
            } else if (T.result == "valid" || T.result == "acceptable") {
                if (!doc.exact) {
                    T.tolerance = t.at("tolerance");
                    flat(T.tolerance);  // readable numbers
                }
                if (t.contains("toleranceFTZ")) {
                    T.toleranceFTZ = t.at("toleranceFTZ");
                    flat(T.toleranceFTZ);
                    T.has_ftz = true;
                }
                if (T.equivalence == "euler-set") {
                    T.rotation = flat(t.at("rotation"));
                    if (T.rotation.size() != 9) throw std::runtime_error("rotation is not 3x3");
                    T.rotationTolerance = t.at("rotationTolerance").get<double>();
                    T.outerJudged = t.at("outerJudged").get<bool>();
                }
                if (T.equivalence == "unit-axis") T.axisNormTolerance = t.at("axisNormTolerance").get<double>();
                if (t.contains("traceTolerance")) {
                    T.has_trace = true;
                    T.trace = unnum(t.at("trace"));
                    T.traceTolerance = t.at("traceTolerance").get<double>();
                }
                if (!doc.exact && T.equivalence != "none" && T.equivalence != "any-of" && T.equivalence != "sign" &&
                    T.equivalence != "unit-axis" && T.equivalence != "euler-set")
                    throw std::runtime_error("equivalence " + T.equivalence + " on a tolerance");
                if (T.equivalence == "any-of" && (!T.expected.is_array() || T.expected.size() < 2 ||
                                                  !T.tolerance.is_array() || T.tolerance.size() != T.expected.size()))
                    throw std::runtime_error("any-of needs lists of answers and tolerances");
                // every expected component has its tolerance (an euler-set answer is three angles)
                if (!doc.exact) {
                    bool any = T.equivalence == "any-of";
                    for (size_t m = 0; m < (any ? T.expected.size() : 1); m++) {
                        size_t ne = flat(any ? T.expected[m] : T.expected).size();
                        if (ne != flat(any ? T.tolerance[m] : T.tolerance).size() ||
                            (T.equivalence == "euler-set" && ne != 3))
                            throw std::runtime_error("tcId " + std::to_string(T.tcId) + ": expected and tolerance differ in size");
                    }
                }
            } else {
                throw std::runtime_error("result " + T.result);
            }
            G.tests.push_back(std::move(T));
        }
        doc.groups.push_back(std::move(G));
    }
    return doc;
}

// --- the judge (vectors_judge.judge) ------------------------------------------------------------

// exact outputs: equal; a null component (either) any finite value
void judge_exact(const Test& t, const std::vector<double>& have) {
    std::vector<Expected> want;
    std::function<void(const json&)> walk = [&](const json& v) {
        if (v.is_array()) {
            for (const auto& x : v) walk(x);
        } else if (v.is_null()) {
            want.push_back({Expected::Null, 0});
        } else if (v.is_number() || (v.is_string() && (v == "NaN" || v == "Infinity" || v == "-Infinity"))) {
            want.push_back({Expected::Num, unnum(v)});
        } else {
            want.push_back({Expected::Other, 0});
        }
    };
    walk(t.expected);
    bool ok = have.size() == want.size();
    for (size_t i = 0; ok && i < have.size(); i++) {
        if (want[i].kind == Expected::Other) ok = false;  // a boolean or a name: never a C++ number
        else if (want[i].kind == Expected::Num) ok = have[i] == want[i].d;
    }
    json got = json::array();
    for (double h : have) got.push_back(jnum(h));
    if (!ok) throw Violation{"got " + show(got) + ", expected " + show(t.expected), INFINITY};
    for (size_t i = 0; i < have.size(); i++)
        if (want[i].kind == Expected::Null && !std::isfinite(have[i]))
            throw Violation{"got " + show(got) + ": a null component still needs a finite answer", INFINITY};
}

// the spec's elementary rotation R_axis(t) (spec.transforms.rotation3), in the wide type
void rotation3(int axis, Wide t, Wide R[3][3]) {
    for (int r = 0; r < 3; r++)
        for (int q = 0; q < 3; q++) R[r][q] = r == q;
    int i = (axis + 1) % 3, j = (axis + 2) % 3;
    Wide c = wcos(t), s = wsin(t);
    R[i][i] = c;
    R[i][j] = -s;
    R[j][i] = s;
    R[j][j] = c;
}

void matmul3(const Wide A[3][3], const Wide B[3][3], Wide C[3][3]) {
    for (int r = 0; r < 3; r++)
        for (int q = 0; q < 3; q++) {
            Wide s = 0;
            for (int k = 0; k < 3; k++) s += A[r][k] * B[k][q];
            C[r][q] = s;
        }
}

// the euler-set rule (properties.euler.euler_set_judge): canonical ranges for the dtype; the rotation
// rebuilt from the answer within rotationTolerance of `rotation` in the geodesic angle
// 2 asin(|A - B|_F / (2 sqrt 2)); the middle angle within its tolerance (exactly); the outer angles
// (mod 2 pi) within theirs where outerJudged. The rebuilt rotation and the wrapped differences are
// formed in quad precision: off by about 1e-33 absolute, against tolerances of 1e-15 and up, so only an
// answer within about 1e-18 of its tolerance (relative) could be judged otherwise than by the Python
// judge's exact arithmetic (1e-5 with an x87 long double).
double judge_euler(const Test& t, const std::vector<double>& g, const std::string& dtype,
                   const std::vector<double>& tol) {
    if (g.size() != 3) throw Violation{"got " + std::to_string(g.size()) + " components, expected 3", INFINITY};
    Seq s = parse_seq(t.inputs.s("seq"));
    double pi_f = dtype == "float64" ? M_PI : (double)(float)M_PI;
    double half_f = dtype == "float64" ? M_PI / 2 : (double)(float)(M_PI / 2);
    std::string seq = t.inputs.s("seq"), what = seq + ": [" + num(g[0]) + ", " + num(g[1]) + ", " + num(g[2]) + "]: ";
    if (!(-pi_f < g[0] && g[0] <= pi_f)) throw Violation{what + "first angle not in (-pi, pi]", INFINITY};
    if (!(-pi_f < g[2] && g[2] <= pi_f)) throw Violation{what + "third angle not in (-pi, pi]", INFINITY};
    if (s.tait_bryan ? !(-half_f <= g[1] && g[1] <= half_f) : !(0 <= g[1] && g[1] <= pi_f))
        throw Violation{what + "middle angle not in " + (s.tait_bryan ? "[-pi/2, pi/2]" : "[0, pi]"), INFINITY};
    // factors in the order they multiply: intrinsic R_i(a) R_j(b) R_k(c), extrinsic R_k(c) R_j(b) R_i(a)
    int axes[3] = {s.i, s.j, s.k};
    Wide A[3][3], B[3][3], C[3][3], AB[3][3], R[3][3];
    int o[3] = {0, 1, 2};
    if (!s.intrinsic) std::swap(o[0], o[2]);
    rotation3(axes[o[0]], g[o[0]], A);
    rotation3(axes[o[1]], g[o[1]], B);
    rotation3(axes[o[2]], g[o[2]], C);
    matmul3(A, B, AB);
    matmul3(AB, C, R);
    Wide f = 0;
    for (int r = 0; r < 3; r++)
        for (int q = 0; q < 3; q++) {
            Wide d = R[r][q] - (Wide)t.rotation[3 * r + q];
            f += d * d;
        }
    Wide geo = 2 * wasin(std::min((Wide)1, wsqrt(f) / (2 * wsqrt((Wide)2))));
    double worst = (double)(geo / t.rotationTolerance);
    if (geo > t.rotationTolerance)
        throw Violation{what + "the rebuilt rotation is " + prec3((double)geo) + " rad from the exact one, rotationTolerance " +
                            prec3(t.rotationTolerance),
                        worst};
    std::vector<double> w = flat(t.expected);
    if (!within(g[1], w[1], tol[1]))
        throw Violation{what + "the middle angle: got " + num(g[1]) + ", expected " + num(w[1]) + ", |error| " +
                            prec3(std::fabs(g[1] - w[1])) + " > tolerance " + prec3(tol[1]),
                        ratio(g[1], w[1], tol[1])};
    worst = std::max(worst, ratio(g[1], w[1], tol[1]));
    if (t.outerJudged) {
        for (int n : {0, 2}) {
            // d modulo 2 pi, into [-pi, pi] (properties.euler.wrap); g - w within 2^-113 of itself
            Wide d = (Wide)g[n] - (Wide)w[n];
            d -= 2 * PI_W * wnint(d / (2 * PI_W));
            double r = (double)(wabs(d) / tol[n]);
            if (wabs(d) > tol[n])
                throw Violation{what + "the " + (n ? "third" : "first") + " angle: expected " + num(w[n]) + ", |error| (mod 2 pi) " +
                                    prec3((double)wabs(d)) + " > tolerance " + prec3(tol[n]),
                                r};
            worst = std::max(worst, r);
        }
    }
    return std::min(worst, 1.0);
}

// RULES.traceTolerance on a 3x3 answer: det > 0, and the trace within traceTolerance of the exact
// angle's. Both in the wide type: the trace's four terms sum exactly in quad (unless they differ in
// size by 2^60), and det's sign has a margin of about 1 for a rotation.
double rotation_rule(const std::vector<double>& h, const Test& t) {
    Wide a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7], i = h[8];
    Wide det = a * (e * i - f * hh) - b * (d * i - f * g) + c * (d * hh - e * g);
    if (!(det > 0)) throw Violation{"det = " + prec3((double)det) + ": not a rotation", INFINITY};
    Wide err = wabs(((Wide)h[0] + h[4]) + h[8] - (Wide)t.trace);
    double r = (double)(err / t.traceTolerance);
    if (err > t.traceTolerance)
        throw Violation{"trace " + num(h[0] + h[4] + h[8]) + ", the exact angle's " + num(t.trace) + ": |error| " +
                            prec3((double)err) + " > traceTolerance " + num(t.traceTolerance),
                        r};
    return r;
}

// a valid or acceptable test: nullopt (exact output, equal) or the worst ratio; throws Violation above 1
std::optional<double> judge(const Test& t, const std::vector<double>& have, bool exact, const std::string& dtype,
                            bool flush) {
    if (exact) {
        judge_exact(t, have);
        return std::nullopt;
    }
    json got = json::array();
    for (double h : have) got.push_back(jnum(h));
    for (double h : have)
        if (!std::isfinite(h)) throw Violation{"non-finite output " + show(got), INFINITY};
    const json& tolj = flush && t.has_ftz ? t.toleranceFTZ : t.tolerance;
    const std::string& eq = t.equivalence;
    if (eq == "euler-set") return judge_euler(t, have, dtype, flat(tolj));
    std::vector<std::pair<std::vector<double>, std::vector<double>>> members;
    if (eq == "any-of") {
        for (size_t m = 0; m < t.expected.size(); m++) members.push_back({flat(t.expected[m]), flat(tolj[m])});
    } else {
        members.push_back({flat(t.expected), flat(tolj)});
        if (eq == "sign") {
            std::vector<double> neg = members[0].first;
            for (double& x : neg) x = -x;
            members.push_back({neg, members[0].second});
        }
    }
    double best = INFINITY;
    std::string detail;
    for (auto& [want, tol] : members) {
        if (have.size() != want.size() || tol.size() != want.size())
            throw Violation{"got " + std::to_string(have.size()) + " components, expected " + std::to_string(want.size()),
                            INFINITY};
        size_t n = eq == "unit-axis" ? 1 : want.size();
        double worst = 0;
        size_t at = 0;
        bool pass = true;
        for (size_t i = 0; i < n; i++) {
            double r = ratio(have[i], want[i], tol[i]);
            if (!within(have[i], want[i], tol[i])) pass = false;
            if (r > worst || i == 0) {
                worst = r;
                at = i;
            }
        }
        // a member passes exactly; its ratio is reported (never above 1 for a passing member)
        double w = pass ? std::min(worst, 1.0) : std::max(worst, std::nextafter(1.0, 2.0));
        if (w < best || detail.empty()) {
            best = std::min(w, best);
            detail = "component " + std::to_string(at) + ": got " + num(have[at]) + ", expected " + num(want[at]) +
                     ", |error| " + prec3(std::fabs(have[at] - want[at])) + " > tolerance " + prec3(tol[at]) + " (" +
                     prec3(worst) + " x)";
        }
    }
    if (eq == "unit-axis" && std::isfinite(best)) {
        double e = unit_error(std::vector<double>(have.begin() + 1, have.end()));
        if (e > t.axisNormTolerance)
            throw Violation{"| |axis| - 1 | = " + prec3(e) + " > " + num(t.axisNormTolerance), e / t.axisNormTolerance};
    }
    if (best > 1) throw Violation{detail, best};
    if (t.has_trace) {
        if (have.size() != 9) throw Violation{"the trace rule needs a 3x3 answer", INFINITY};
        best = std::max(best, rotation_rule(have, t));
    }
    return best;
}

struct Outcome {
    std::string status;  // pass | fail | skip
    std::optional<double> ratio;
    json answer;
    std::string message;
};

Outcome run_test(const OpFn& fn, const Test& t, const std::string& dtype, bool exact, bool flush) {
    if (flush && t.flags.count("Subnormal")) return {"skip", {}, nullptr, "subnormal input on a target that flushes subnormals"};
    std::vector<double> got;
    try {
        got = fn(t.inputs, dtype == "float64" ? Dtype::f64 : Dtype::f32);
    } catch (const Unsupported& e) {
        return {"skip", {}, nullptr, e.what()};
    } catch (const std::exception& e) {
        // neither library signals bad input by an exception: any exception is a crash of the mapping or
        // the library, never a rejection of the input
        return {"fail", INFINITY, "raises", std::string("raised: ") + e.what()};
    }
    if (t.result == "invalid") {
        json answer = json::array();
        for (double h : got) answer.push_back(jnum(h));
        bool any = false, all = !got.empty();
        for (double h : got) {
            any = any || std::isnan(h);
            all = all && std::isnan(h);
        }
        bool pass = t.expect == "nan" ? any : t.expect == "raise-or-nan" ? all : false;
        if (pass) return {"pass", {}, answer, ""};
        return {"fail", INFINITY, answer, t.comment + ": gave " + show(answer) + " (expected " + t.expect + ")"};
    }
    json answer = answer_json(got, t.expected, t.equivalence);
    try {
        return {"pass", judge(t, got, exact, dtype, flush), answer, ""};
    } catch (const Violation& v) {
        return {"fail", v.ratio, answer, v.msg};
    } catch (const Unsupported& e) {
        return {"skip", {}, nullptr, e.what()};
    }
}

// --- known deviations (as check.mjs's applyKnown) --------------------------------------------------

// the law pattern of a deviation: * any run of characters, ? any one character
bool glob_match(const char* p, const char* s) {
    if (*p == '*') return glob_match(p + 1, s) || (*s && glob_match(p, s + 1));
    if (!*p) return !*s;
    return *s && (*p == '?' || *p == *s) && glob_match(p + 1, s + 1);
}

struct Result {
    std::string law, dtype, status = "pass", message;
    int examples = 0, pass = 0, fail = 0, skipped = 0;
    std::vector<int> failing;
    std::optional<double> worst;
    json first;
};

std::vector<json> apply_known(std::vector<Result>& results, const json& known) {
    std::set<size_t> used;
    const json& devs = known.at("deviations");
    for (auto& r : results) {
        if (r.status != "fail") continue;
        for (size_t i = 0; i < devs.size(); i++) {
            const json& dv = devs[i];
            if (r.status != "fail" || !glob_match(dv.at("law").get<std::string>().c_str(), r.law.c_str())) continue;
            if (dv.contains("dtype") && dv.at("dtype").get<std::string>() != r.dtype) continue;
            if (dv.contains("tcIds")) {
                std::set<int> ids;
                for (const auto& x : dv.at("tcIds")) ids.insert(x.get<int>());
                if (!std::all_of(r.failing.begin(), r.failing.end(), [&](int t) { return ids.count(t) > 0; })) continue;
            }
            r.status = "known";
            r.message = "known: " + dv.at("reason").get<std::string>() +
                        (dv.contains("url") ? " (" + dv.at("url").get<std::string>() + ")" : "") + " [" + r.message + "]";
            used.insert(i);
        }
    }
    std::vector<json> stale;
    for (size_t i = 0; i < devs.size(); i++)
        if (!used.count(i)) stale.push_back(devs[i]);
    return stale;
}

// --- the run --------------------------------------------------------------------------------------

const char* USAGE =
    "usage: check --lib eigen|glm --vectors DIR [--json OUT] [--known FILE] [--id ID ...] [--record FILE]"
    " [--plant NAME (build/check-planted only)]";

[[noreturn]] void usage(const std::string& msg) {
    std::cerr << "check: " << msg << "\n" << USAGE << "\n";
    std::exit(2);
}

json read_json(const fs::path& file, const std::string& what) {
    std::ifstream in(file, std::ios::binary);
    if (!in) usage("cannot read " + what + " " + file.string());
    try {
        return json::parse(in);
    } catch (const json::exception& e) {
        usage("cannot read " + what + " " + file.string() + ": " + e.what());
    }
}

// whether the CPU flushes subnormal results of this dtype to zero (it does not with the flags of
// the Makefile; checked, since a flushing target is judged by toleranceFTZ and skips Subnormal tests)
bool flushes() {
    volatile double d = std::numeric_limits<double>::min();
    volatile float f = std::numeric_limits<float>::min();
    return d / 2 == 0 || f / 2 == 0;
}

}  // namespace

int main(int argc, char** argv) {
    std::string lib, vectors, json_out, known_file, plant, record;
    std::vector<std::string> ids;
    for (int i = 1; i < argc; i++) {
        std::string k = argv[i];
        if (k == "--id") {
            while (i + 1 < argc && std::string(argv[i + 1]).rfind("--", 0) != 0) ids.push_back(argv[++i]);
            if (ids.empty()) usage("--id needs at least one spec ID");
        } else if (k == "--lib" || k == "--vectors" || k == "--json" || k == "--known" || k == "--plant" || k == "--record") {
            if (i + 1 >= argc) usage(k + " needs a value");
            std::string v = argv[++i];
            (k == "--lib" ? lib : k == "--vectors" ? vectors : k == "--json" ? json_out : k == "--known" ? known_file
             : k == "--plant" ? plant : record) = v;
        } else if (k == "--help" || k == "-h") {
            std::cout << USAGE << "\n";
            return 0;
        } else {
            usage("unknown argument " + k);
        }
    }
    if (lib.empty()) usage("--lib eigen|glm is required");
    if (lib != "eigen" && lib != "glm") usage("--lib " + lib + ": eigen or glm");
    if (vectors.empty()) usage("--vectors DIR is required");
    if (!fs::is_directory(vectors)) usage("no such folder: " + vectors);

    Library L = lib == "eigen" ? eigen_library() : glm_library();
    if (!plant.empty()) {
        if (plants().empty()) usage("--plant: this binary has no planted bugs (build/check-planted has)");
        auto p = std::find_if(plants().begin(), plants().end(), [&](const Plant& x) { return x.name == plant; });
        if (p == plants().end()) {
            std::string names;
            for (const auto& x : plants()) names += " " + x.name + " (" + x.lib + ")";
            usage("--plant " + plant + ": none of" + names);
        }
        if (p->lib != lib) usage("--plant " + plant + " is a bug in the " + p->lib + " mapping, not " + lib + "'s");
        L.ops[p->id] = p->fn;
    }
    json known = {{"deviations", json::array()}};
    if (!known_file.empty()) {
        known = read_json(known_file, "known-deviations file");
        if (!known.is_object() || !known.contains("deviations") || !known["deviations"].is_array())
            usage(known_file + ": no \"deviations\" list");
        for (const auto& dv : known["deviations"])
            if (!dv.is_object() || !dv.contains("law") || !dv["law"].is_string() || !dv.contains("reason") ||
                !dv["reason"].is_string())
                usage(known_file + ": every deviation needs a \"law\" and a \"reason\"");
        if (known.contains("target") && known["target"] != L.name)
            usage(known_file + " is for " + known["target"].dump() + ", not " + L.name);
    }

    // every file read (and its tests converted) before anything is judged
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(vectors))
        if (e.path().extension() == ".json" && e.path().filename() != "schema.json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    std::vector<Doc> docs;
    std::set<std::string> seen;
    for (const auto& f : files) {
        json d = read_json(f, "vectors file");
        if (!d.is_object() || d.value("schema", json()) != "cgconform-vectors") continue;
        // version 2 added the rules beside the tolerance (traceTolerance): another version may mean otherwise
        if (d.value("schemaVersion", json()) != SCHEMA_VERSION)
            usage(f.filename().string() + ": schemaVersion " + d.value("schemaVersion", json()).dump() +
                  ": this check reads version " + std::to_string(SCHEMA_VERSION) + " only");
        std::string id = d.value("specId", std::string());
        if (!ids.empty() && std::find(ids.begin(), ids.end(), id) == ids.end()) continue;
        try {
            docs.push_back(read_doc(f, d));
        } catch (const std::exception& e) {
            usage("vectors file " + f.string() + " is malformed: " + e.what());
        }
        if (!seen.insert(id).second) usage("two vectors files hold spec ID " + id);
    }
    if (docs.empty()) usage("no cgconform-vectors files in " + vectors);
    for (const auto& id : ids)
        if (!seen.count(id)) usage("no vectors file for spec ID " + id + " in " + vectors);

    const bool flush = flushes();
    // --record: every test's outcome and answer, one JSON object a line (for reading the findings)
    std::ofstream rec;
    if (!record.empty()) {
        rec.open(record);
        if (!rec) usage("cannot write " + record);
    }
    std::vector<Result> results;
    for (const auto& doc : docs) {
        auto op = L.ops.find(doc.specId);
        for (const auto& g : doc.groups) {
            Result res;
            res.law = g.law;
            res.dtype = g.dtype;
            if (op == L.ops.end()) {
                res.status = "skip";
                res.message = L.name + " lacks " + doc.specId;
                res.skipped = int(g.tests.size());
                results.push_back(res);
                continue;
            }
            const Test* first = nullptr;
            Outcome first_o;
            std::string skip_why;
            for (const auto& t : g.tests) {
                Outcome o = run_test(op->second, t, g.dtype, doc.exact, flush);
                if (rec.is_open())
                    rec << json({{"specId", doc.specId}, {"law", g.law}, {"dtype", g.dtype}, {"tcId", t.tcId},
                                 {"status", o.status}, {"got", o.answer}, {"message", o.message}})
                               .dump()
                        << "\n";
                if (o.status == "skip") {
                    res.skipped++;
                    if (skip_why.empty()) skip_why = o.message;
                    continue;
                }
                res.examples++;
                if (o.status == "fail") {
                    res.failing.push_back(t.tcId);
                    if (!first) {
                        first = &t;
                        first_o = o;
                    }
                }
                if (t.result != "invalid" && o.ratio && (!res.worst || *o.ratio > *res.worst)) res.worst = o.ratio;
            }
            res.fail = int(res.failing.size());
            res.pass = res.examples - res.fail;
            if (first) {
                res.status = "fail";
                res.message = std::to_string(res.fail) + " of " + std::to_string(res.examples) + " tests fail; first, tcId " +
                              std::to_string(first->tcId) + ": inputs " + show(first->raw_inputs) + ": " + first_o.message +
                              (first->result != "invalid" ? "; got " + show(first_o.answer) + ", expected " + show(first->expected) : "");
                res.first = {{"tcId", first->tcId}, {"inputs", first->raw_inputs}, {"got", first_o.answer},
                             {"expected", first->expected}, {"ratio", first_o.ratio ? jnum(*first_o.ratio) : json(nullptr)}};
            } else if (res.examples == 0) {
                res.status = "skip";
                res.message = res.skipped ? std::to_string(res.skipped) + " tests skipped (not expressible in " + L.name + ": " +
                                                skip_why + ")"
                                          : "no test";
            }
            results.push_back(res);
        }
    }
    std::vector<json> stale = apply_known(results, known);

    std::map<std::string, int> n = {{"pass", 0}, {"fail", 0}, {"skip", 0}, {"known", 0}};
    int judged = 0;
    for (const auto& r : results) {
        n[r.status]++;
        judged += r.examples;
        std::string st = r.status;
        for (char& ch : st) ch = char(std::toupper((unsigned char)ch));
        st.resize(std::max<size_t>(st.size(), 5), ' ');
        std::string fails;
        for (size_t i = 0; i < r.failing.size(); i++) fails += (i ? "," : "") + std::to_string(r.failing[i]);
        std::cout << st << " " << r.law << " " << r.dtype << ": " << r.pass << " pass, " << r.fail << " fail, " << r.skipped
                  << " skipped; worst " << (r.worst ? prec3(*r.worst) : "-") << (r.message.empty() ? "" : "; " + r.message)
                  << (r.failing.size() > 1 ? "; failing tcIds " + fails : "") << "\n";
    }
    for (const auto& dv : stale)
        std::cout << "STALE deviation (matched no failing group): " << dv["law"].get<std::string>()
                  << (dv.contains("dtype") ? " " + dv["dtype"].get<std::string>() : "") << ": " << dv["reason"].get<std::string>()
                  << "\n";
    std::cout << L.name << " " << L.version << ": " << results.size() << " groups: " << n["pass"] << " pass, " << n["fail"]
              << " fail, " << n["known"] << " known, " << n["skip"] << " skip; " << stale.size() << " stale deviations; "
              << judged << " tests judged" << (plant.empty() ? "" : "; planted bug " + plant) << "\n";

    if (!json_out.empty()) {
        json out = {{"target", L.name}, {"version", L.version}, {"planted", plant.empty() ? json(nullptr) : json(plant)}};
        json mapped = json::array();
        for (const auto& [id, _] : L.ops) mapped.push_back(id);  // std::map: sorted
        out["mapped"] = mapped;
        json rs = json::array();
        for (const auto& r : results) {
            json j = {{"law", r.law},
                      {"dtype", r.dtype},
                      {"status", r.status},
                      {"examples", r.examples},
                      {"failing", r.failing},
                      {"message", r.message},
                      {"worst", r.worst ? jnum(*r.worst) : json(nullptr)},
                      {"counts", {{"pass", r.pass}, {"fail", r.fail}, {"skipped", r.skipped}}}};
            if (!r.first.is_null()) j["first"] = r.first;
            rs.push_back(j);
        }
        out["results"] = rs;
        out["stale"] = stale;
        std::ofstream o(json_out);
        if (!o) usage("cannot write " + json_out);
        o << out.dump(1) << "\n";
    }
    if (judged == 0) {
        std::cerr << "check: nothing judged (every group skipped): no verdict\n";
        return 2;
    }
    return n["fail"] ? 1 : 0;
}
