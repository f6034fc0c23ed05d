#pragma once
// The reference fuzzy engine (fuzzylite 6, a test-only dependency) built from a FuzzyDef with
// the settings ARCHITECTURE.md section 2 fixes: AND min, implication min, aggregation max,
// centroid.
#include <memory>

#include "sim/fuzzy.hpp"

namespace fl {
class Engine;
}

namespace testing_support {

class FuzzyliteController {
public:
    FuzzyliteController(const sim::FuzzyDef& def, int centroid_resolution);
    ~FuzzyliteController();
    double integrity(double distance, double separation);

private:
    std::unique_ptr<fl::Engine> engine_;
};

}  // namespace testing_support
