#include "sim/fuzzy.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace sim {
namespace {

// One linear piece y in [y0, y1] -> m * y + k of a clipped output term.
struct Piece {
    double y0, y1, m, k;
};

constexpr int kMaxTerms = 8;
constexpr int kMaxPieces = 3 * kMaxTerms;
constexpr int kMaxBreaks = 4 + 5 * kMaxTerms + kMaxPieces * kMaxPieces / 2;

// The linear pieces of triangle `t` clipped at height w (0 < w <= 1).
int clipped_pieces(const Triangle& t, double w, Piece* out) {
    int n = 0;
    const double rise_end = t.a + w * (t.b - t.a);
    const double fall_start = t.c - w * (t.c - t.b);
    if (t.b > t.a) {
        const double m = 1.0 / (t.b - t.a);
        out[n++] = {t.a, rise_end, m, -t.a * m};
    }
    out[n++] = {rise_end, fall_start, 0.0, w};
    if (t.c > t.b) {
        const double m = -1.0 / (t.c - t.b);
        out[n++] = {fall_start, t.c, m, -t.c * m};
    }
    return n;
}

// An output term that fires, clipped at its strength w (> 0).
struct Firing {
    const Triangle* shape;
    double w;
};

double aggregate(const Firing* firing, int count, double y) {
    double value = 0.0;
    for (int t = 0; t < count; ++t)
        value = std::max(value, std::min(firing[t].w, firing[t].shape->membership(y)));
    return value;
}

// Insertion sort: the few breakpoints of one evaluation (about a dozen) sort fastest this way.
void sort_small(double* first, double* last) {
    for (double* i = first + 1; i < last; ++i) {
        const double v = *i;
        double* j = i;
        for (; j > first && *(j - 1) > v; --j)
            *j = *(j - 1);
        *j = v;
    }
}

std::string describe(const char* input, const FuzzyTerm& term, const char* problem) {
    return std::string("fuzzy.") + input + "." + term.name + ": " + problem;
}

std::string validate_terms(const char* input, const std::vector<FuzzyTerm>& terms) {
    if (terms.empty()) {
        return std::string("fuzzy.") + input + ": needs at least one term";
    }
    if (terms.size() > kMaxTerms) {
        return std::string("fuzzy.") + input + ": at most 8 terms";
    }
    for (const FuzzyTerm& term : terms) {
        const Triangle& t = term.shape;
        if (!(t.a >= 0.0 && t.c <= 1.0)) {
            return describe(input, term, "feet must lie in [0, 1]");
        }
        if (!(t.a <= t.b && t.b <= t.c) || !(t.a < t.c)) {
            return describe(input, term, "must be [a, b, c] with a <= b <= c and a < c");
        }
    }
    return "";
}

// Every foot and peak, and the midpoints between them: membership > 0 regions are unions of
// intervals ending at these points, so firing is decided exactly by testing them.
std::vector<double> critical_points(const std::vector<FuzzyTerm>& terms) {
    std::vector<double> points = {0.0, 1.0};
    for (const FuzzyTerm& term : terms) {
        points.insert(points.end(), {term.shape.a, term.shape.b, term.shape.c});
    }
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    const std::size_t n = points.size();
    for (std::size_t i = 1; i < n; ++i) {
        points.push_back(0.5 * (points[i - 1] + points[i]));
    }
    return points;
}

}  // namespace

double Triangle::membership(double x) const {
    if (x < a || x > c)
        return 0.0;
    if (x == b)
        return 1.0;
    if (x < b)
        return (x - a) / (b - a);
    return (c - x) / (c - b);
}

FuzzyDef default_fuzzy() {
    FuzzyDef def;
    def.distance = {
        {"near", {0.0, 0.0, 0.3}}, {"medium", {0.15, 0.4, 0.65}}, {"far", {0.5, 1.0, 1.0}}};
    def.separation = {
        {"close", {0.0, 0.0, 0.45}}, {"medium", {0.3, 0.55, 0.8}}, {"far", {0.65, 1.0, 1.0}}};
    def.integrity = {
        {"low", {0.0, 0.0, 0.4}}, {"medium", {0.2, 0.5, 0.8}}, {"high", {0.6, 1.0, 1.0}}};
    enum { near, medium_d, far_d };
    enum { close, medium_s, far_s };
    enum { low, medium_i, high };
    def.rules = {
        {near, std::nullopt, low},   // an obstacle is close: avoid it first
        {std::nullopt, far_s, low},  // cut off from the swarm: rejoin it first
        {medium_d, close, medium_i}, {medium_d, medium_s, medium_i},
        {far_d, close, high},        {far_d, medium_s, medium_i},
    };
    def.mu_max = 1.0;
    return def;
}

std::string validate_fuzzy(const FuzzyDef& def) {
    for (const auto& [input, terms] :
         {std::pair{"distance", &def.distance}, std::pair{"separation", &def.separation},
          std::pair{"integrity", &def.integrity}}) {
        if (auto problem = validate_terms(input, *terms); !problem.empty())
            return problem;
    }
    if (!(def.mu_max >= 0.0 && def.mu_max <= 100.0)) {
        return "fuzzy.mu_max: must be in [0, 100]";
    }
    if (def.rules.empty()) {
        return "fuzzy.rules: needs at least one rule";
    }
    for (std::size_t r = 0; r < def.rules.size(); ++r) {
        if (!def.rules[r].distance && !def.rules[r].separation) {
            return "fuzzy.rules[" + std::to_string(r) + "].if: must name distance or separation";
        }
    }
    const FuzzyController controller(def);
    for (double d : critical_points(def.distance)) {
        for (double s : critical_points(def.separation)) {
            FuzzyTrace trace;
            controller.integrity(d, s, &trace);
            if (*std::max_element(trace.rule_strength.begin(), trace.rule_strength.end()) <= 0.0) {
                std::ostringstream out;
                out << "fuzzy.rules: no rule fires at distance " << d << ", separation " << s;
                return out.str();
            }
        }
    }
    return "";
}

FuzzyController::FuzzyController(FuzzyDef def) : def_(std::move(def)) {}

double FuzzyController::integrity(double distance, double separation, FuzzyTrace* trace) const {
    distance = std::clamp(distance, 0.0, 1.0);
    separation = std::clamp(separation, 0.0, 1.0);
    // Each input term's membership once, however many rules name it.
    std::array<double, kMaxTerms> near{}, apart{};
    for (std::size_t t = 0; t < def_.distance.size(); ++t)
        near[t] = def_.distance[t].shape.membership(distance);
    for (std::size_t t = 0; t < def_.separation.size(); ++t)
        apart[t] = def_.separation[t].shape.membership(separation);
    std::array<double, kMaxTerms> strength{};  // per integrity term
    if (trace)
        trace->rule_strength.clear();
    for (const FuzzyRule& rule : def_.rules) {
        double w = 1.0;
        if (rule.distance)
            w = std::min(w, near[*rule.distance]);
        if (rule.separation)
            w = std::min(w, apart[*rule.separation]);
        strength[rule.integrity] = std::max(strength[rule.integrity], w);
        if (trace)
            trace->rule_strength.push_back(w);
    }

    std::array<Piece, kMaxPieces> pieces;
    std::array<double, kMaxBreaks> breaks;
    std::array<Firing, kMaxTerms> firing;
    int np = 0, nb = 0, nf = 0;
    breaks[nb++] = 0.0;
    breaks[nb++] = 1.0;
    for (std::size_t t = 0; t < def_.integrity.size(); ++t) {
        if (strength[t] > 0.0) {
            firing[nf++] = {&def_.integrity[t].shape, strength[t]};
            const int first = np;
            np += clipped_pieces(def_.integrity[t].shape, strength[t], pieces.data() + np);
            for (int p = first; p < np; ++p)
                breaks[nb++] = pieces[p].y0;
            breaks[nb++] = pieces[np - 1].y1;
        }
    }
    // Where two pieces cross, the maximum may switch from one to the other.
    for (int p = 0; p < np; ++p) {
        for (int q = p + 1; q < np; ++q) {
            if (pieces[p].m == pieces[q].m)
                continue;
            const double y = (pieces[q].k - pieces[p].k) / (pieces[p].m - pieces[q].m);
            if (y > std::max(pieces[p].y0, pieces[q].y0) &&
                y < std::min(pieces[p].y1, pieces[q].y1)) {
                breaks[nb++] = y;
            }
        }
    }
    sort_small(breaks.data(), breaks.data() + nb);

    // Between breakpoints the aggregate is linear: take it from two interior points (this also
    // gets a shoulder's jump right) and integrate exactly.
    double area = 0.0, moment = 0.0;
    for (int i = 1; i < nb; ++i) {
        const double y0 = breaks[i - 1], y1 = breaks[i], h = y1 - y0;
        if (h <= 0.0)
            continue;
        const double v1 = aggregate(firing.data(), nf, y0 + h / 3.0);
        const double v2 = aggregate(firing.data(), nf, y0 + 2.0 * h / 3.0);
        const double m0 = 2.0 * v1 - v2;  // the line through them, at y0
        const double m1 = 2.0 * v2 - v1;  // and at y1
        area += 0.5 * (m0 + m1) * h;
        moment += h * (y0 * (2.0 * m0 + m1) + y1 * (m0 + 2.0 * m1)) / 6.0;
    }
    const double result = area > 0.0 ? std::clamp(moment / area, 0.0, 1.0) : 0.0;
    if (trace) {
        trace->term_strength.assign(strength.begin(), strength.begin() + def_.integrity.size());
        trace->integrity = result;
    }
    return result;
}

}  // namespace sim
