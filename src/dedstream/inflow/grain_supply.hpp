#pragma once
// What an engine draws its grains from: the case's InflowSource, or a fixed
// list (a recorded inflow.csv, a test's hand-made encounter).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dedstream/inflow/inflow_source.hpp"

namespace dedstream::inflow {

class GrainSupply {
public:
    virtual ~GrainSupply() = default;
    // The next grain in order of entry, or nothing when all have entered.
    virtual std::optional<InflowGrain> next() = 0;
    // Another place for a grain whose place is taken; false if impossible.
    virtual bool redraw_position(InflowGrain& grain) const = 0;
    virtual std::int64_t total() const = 0;
    // The same grains again, from the first (for a second run of one inflow).
    virtual std::unique_ptr<GrainSupply> restart() const = 0;
};

// The case's own stream of grains.
class SourceSupply final : public GrainSupply {
public:
    SourceSupply(const model::Case& c, const ResolvedStream& stream)
        : case_(c), stream_(stream), source_(case_, stream_) {}
    explicit SourceSupply(const model::Case& c) : SourceSupply(c, ResolvedStream(c)) {}
    std::optional<InflowGrain> next() override { return source_.next(); }
    bool redraw_position(InflowGrain& g) const override { return source_.redraw_position(g); }
    std::int64_t total() const override { return source_.total(); }
    std::unique_ptr<GrainSupply> restart() const override { return std::make_unique<SourceSupply>(case_, stream_); }

private:
    model::Case case_;
    ResolvedStream stream_;
    InflowSource source_;
};

// A fixed list of grains, ids 0..n-1 in order of entry time, at t >= 0.
// Places cannot be redrawn: an overlap at entry is an error in the list, and
// with `origins` (where each grain was read, "inflow.csv:17") it is an
// InputError naming that line.
class ListedSupply final : public GrainSupply {
public:
    explicit ListedSupply(std::vector<InflowGrain> grains, std::vector<std::string> origins = {});
    std::optional<InflowGrain> next() override;
    bool redraw_position(InflowGrain& grain) const override;
    std::int64_t total() const override { return static_cast<std::int64_t>(grains_.size()); }
    std::unique_ptr<GrainSupply> restart() const override { return std::make_unique<ListedSupply>(grains_); }
    const std::vector<InflowGrain>& grains() const { return grains_; }

private:
    std::vector<InflowGrain> grains_;
    std::vector<std::string> origins_;
    std::size_t next_ = 0;
};

}  // namespace dedstream::inflow
