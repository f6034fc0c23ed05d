#include "study/condition_summary.hpp"

#include <array>
#include <cmath>

namespace server {
namespace {

// Student's t at 0.975 for 1 .. 30 degrees of freedom; beyond, the normal's 1.96 is within 2 %.
double t975(int df) {
    static constexpr std::array<double, 30> kTable = {
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
        2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
        2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
    return df <= 30 ? kTable[static_cast<std::size_t>(df - 1)] : 1.96;
}

double value_or_nan(const TrialData& d, const std::string& name) {
    const auto it = d.measures.find(name);
    return it == d.measures.end() ? std::nan("") : it->second;
}

}  // namespace

Interval t_interval(const std::vector<double>& values) {
    Interval out;
    out.n = static_cast<int>(values.size());
    if (out.n == 0)
        return out;
    double sum = 0;
    for (const double v : values)
        sum += v;
    out.mean = sum / out.n;
    out.low = out.high = out.mean;
    if (out.n < 2)
        return out;
    double squares = 0;
    for (const double v : values)
        squares += (v - out.mean) * (v - out.mean);
    const double half = t975(out.n - 1) * std::sqrt(squares / (out.n - 1)) / std::sqrt(out.n);
    out.low = out.mean - half;
    out.high = out.mean + half;
    return out;
}

Interval wilson_interval(int successes, int n) {
    Interval out;
    out.n = n;
    if (n == 0)
        return out;
    constexpr double z = 1.959964;
    const double p = static_cast<double>(successes) / n;
    const double centre = (p + z * z / (2.0 * n)) / (1 + z * z / n);
    const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z * z / n);
    out.mean = p;
    out.low = std::max(0.0, centre - half);
    out.high = std::min(1.0, centre + half);
    return out;
}

std::vector<ConditionSummary> summarise(const StudyProtocol& protocol,
                                        const std::vector<TrialData>& data) {
    std::vector<ConditionSummary> out;
    for (const auto& condition : protocol.conditions) {
        std::vector<double> times, contacts, tlx;
        int trials = 0, successes = 0;
        for (const auto& d : data) {
            if (d.condition != condition.name || d.training || d.trial.state != "done" ||
                d.measures.empty())
                continue;
            ++trials;
            if (value_or_nan(d, "success") == 1) {
                ++successes;
                times.push_back(value_or_nan(d, "completion_time_s"));
            }
            contacts.push_back(value_or_nan(d, "robot_contacts") +
                               value_or_nan(d, "wall_contacts"));
            if (d.tlx)
                tlx.push_back(*d.tlx);
        }
        if (trials == 0)
            continue;
        out.push_back({condition.name, wilson_interval(successes, trials), t_interval(times),
                       t_interval(contacts), t_interval(tlx)});
    }
    return out;
}

}  // namespace server
