#include "dedstream/inflow/grain_supply.hpp"

#include <stdexcept>
#include <string>

namespace dedstream::inflow {

ListedSupply::ListedSupply(std::vector<InflowGrain> grains) : grains_(std::move(grains)) {
    for (std::size_t i = 0; i < grains_.size(); ++i) {
        if (grains_[i].id != static_cast<std::int64_t>(i))
            throw std::invalid_argument("listed grains must be numbered 0..n-1 in order; grain " + std::to_string(i) +
                                        " has id " + std::to_string(grains_[i].id));
        if (i > 0 && grains_[i].time_s < grains_[i - 1].time_s)
            throw std::invalid_argument("listed grains must be in order of entry time; grain " + std::to_string(i) +
                                        " enters before grain " + std::to_string(i - 1));
    }
}

std::optional<InflowGrain> ListedSupply::next() {
    if (next_ >= grains_.size()) return std::nullopt;
    return grains_[next_++];
}

}  // namespace dedstream::inflow
