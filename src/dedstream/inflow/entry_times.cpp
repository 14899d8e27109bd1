#include "dedstream/inflow/entry_times.hpp"

#include <cmath>

#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/model/size_distribution.hpp"

namespace dedstream::inflow {

double insertion_rate_per_s(const model::Powder& powder, const model::Process& process) {
    return process.deposition_rate_kg_s / model::SizeDistribution::of(powder).mean_mass_kg(powder.density_kg_m3);
}

EntryTimes::EntryTimes(const model::Case& c, double rate_per_s)
    : timing_(c.process.insertion),
      outlets_(outlet_count(c.nozzle)),
      rate_per_s_(rate_per_s),
      rng_(c.run.seed, RandomStream::insertion_timing) {
    schedule();
}

void EntryTimes::next() {
    ++index_;
    schedule();
}

void EntryTimes::schedule() {
    if (timing_ == model::InsertionTiming::regular) {
        time_s_ = static_cast<double>(index_) / rate_per_s_;
        outlet_ = static_cast<int>(index_ % outlets_);
    } else {
        const double gap = -std::log(rng_.uniform_open_zero()) / rate_per_s_;
        time_s_ = (index_ == 0 ? 0.0 : time_s_) + gap;
        outlet_ = static_cast<int>(rng_.below(static_cast<std::uint64_t>(outlets_)));
    }
}

}  // namespace dedstream::inflow
