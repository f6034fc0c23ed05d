#pragma once
// The Prometheus text format (version 0.0.4) in one place, for /metrics and the cluster's own
// figures: a family's HELP and TYPE lines, then its samples.
#include <ostream>
#include <string_view>

namespace server::prometheus {

// "# HELP name help" and "# TYPE name type" (counter, gauge, histogram).
inline void family(std::ostream& out, std::string_view name, std::string_view type,
                   std::string_view help) {
    out << "# HELP " << name << ' ' << help << "\n# TYPE " << name << ' ' << type << '\n';
}

// One sample: `name` with its labels, if any ("x_total{role=\"edge\"}"), and the value.
template <class T>
void sample(std::ostream& out, std::string_view name, const T& value) {
    out << name << ' ' << value << '\n';
}

// A family of one sample without labels.
template <class T>
void single(std::ostream& out, std::string_view name, std::string_view type, std::string_view help,
            const T& value) {
    family(out, name, type, help);
    sample(out, name, value);
}

}  // namespace server::prometheus
