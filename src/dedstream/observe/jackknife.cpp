#include "dedstream/observe/jackknife.hpp"

#include <cmath>
#include <limits>

namespace dedstream::observe {

double jackknife_standard_error(const std::vector<double>& leave_one_out) {
    const auto n = static_cast<double>(leave_one_out.size());
    if (leave_one_out.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    double mean = 0.0;
    for (double w : leave_one_out) {
        if (!std::isfinite(w)) return std::numeric_limits<double>::quiet_NaN();
        mean += w;
    }
    mean /= n;
    double squares = 0.0;
    for (double w : leave_one_out) squares += (w - mean) * (w - mean);
    return std::sqrt((n - 1.0) / n * squares);
}

}  // namespace dedstream::observe
