#pragma once
// Per-condition means with 95 % confidence intervals of a study's trials, for its report
// (`swarmpilot study report`): over the trials that ended by their end rule (state done), outside
// training, one value a trial. A mean's interval is Student's t (n - 1 degrees of freedom), a
// share's (success) Wilson's score interval, which stays within [0, 1] for small n.
#include <optional>
#include <string>
#include <vector>

#include "study/study_export.hpp"

namespace server {

struct Interval {
    int n = 0;
    double mean = 0;
    double low = 0, high = 0;  // the 95 % interval; equal to the mean when n < 2 (for t)
};

// 95 % intervals: Student's t of `values`; Wilson's of `successes` among `n`.
Interval t_interval(const std::vector<double>& values);
Interval wilson_interval(int successes, int n);

struct ConditionSummary {
    std::string condition;
    Interval success;          // share of trials with every robot in the goal
    Interval completion_time;  // s, over the successful trials
    Interval contacts;         // robot-robot plus robot-wall contacts a trial
    Interval tlx;              // raw TLX, over the trials with one
};

// In the protocol's order of conditions; conditions without a done trial are left out.
std::vector<ConditionSummary> summarise(const StudyProtocol& protocol,
                                        const std::vector<TrialData>& data);

}  // namespace server
