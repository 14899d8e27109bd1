#include "dedstream/observe/measurements.hpp"

#include <limits>
#include <numeric>

namespace dedstream::observe {

CollidedFraction::CollidedFraction(std::vector<double> standoffs_m, std::int64_t total_grains)
    : standoffs_m_(std::move(standoffs_m)),
      total_(total_grains),
      collided_(standoffs_m_.size(), std::vector<std::uint8_t>(static_cast<std::size_t>(total_grains), 0)),
      counts_(standoffs_m_.size(), 0) {}

void CollidedFraction::mark(std::size_t s, std::int64_t grain) {
    auto& flag = collided_[s][static_cast<std::size_t>(grain)];
    if (!flag) {
        flag = 1;
        ++counts_[s];
    }
}

void CollidedFraction::on_contact_began(const ContactRecord& c) {
    for (std::size_t s = 0; s < standoffs_m_.size(); ++s) {
        if (c.point.z >= 0.0 && c.point.z <= standoffs_m_[s]) {
            mark(s, c.grain_i);
            mark(s, c.grain_j);
        }
    }
}

double CollidedFraction::fraction(std::size_t s) const {
    return total_ > 0 ? static_cast<double>(counts_[s]) / static_cast<double>(total_) : 0.0;
}

void ReboundAngles::on_contact_ended(const ContactRecord& c) {
    if (c.ended_by_exit) ++ended_by_exit_;
    angles_deg_.push_back(c.rebound_i_deg());
    angles_deg_.push_back(c.rebound_j_deg());
}

double ReboundAngles::mean_deg() const {
    if (angles_deg_.empty()) return std::numeric_limits<double>::quiet_NaN();
    return std::accumulate(angles_deg_.begin(), angles_deg_.end(), 0.0) / static_cast<double>(angles_deg_.size());
}

}  // namespace dedstream::observe
