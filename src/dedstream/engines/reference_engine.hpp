#pragma once
// The reference engine: the whole stream advanced step by step with the
// TimeStepper, as YADE does it. It is the correctness baseline every faster
// engine is checked against.
#include "dedstream/engines/engine.hpp"

namespace dedstream::engines {

class ReferenceEngine final : public Engine {
public:
    std::string name() const override { return "reference"; }
    using Engine::run;
    RunStats run(const model::Case& c, const inflow::ResolvedStream& stream, inflow::GrainSupply& supply,
                 observe::Observer& observer, ProgressSink* progress) override;
};

}  // namespace dedstream::engines
