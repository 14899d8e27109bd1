#include "dedstream/inflow/resolved_stream.hpp"

#include "dedstream/gas/gas_model.hpp"
#include "dedstream/inflow/entry_times.hpp"
#include "dedstream/inflow/steady_state.hpp"

namespace dedstream::inflow {

ResolvedStream::ResolvedStream(const model::Case& c)
    : speeds(c),
      outlets(outlet_frames(c.nozzle)),
      insertion_rate_per_s(inflow::insertion_rate_per_s(c.powder, c.process)),
      spawn_height_m(inflow::spawn_height_m(c.nozzle)),
      flight_time_s(steady_state_flight_time_s(c, speeds)),
      law(motion::FlightLaw::of(c)),
      drag(gas::drag_law_of(c, speeds.carrier_gas_m_s(), outlets)) {}

}  // namespace dedstream::inflow
