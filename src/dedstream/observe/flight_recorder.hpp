#pragma once
// Every grain's free flights, kept for the observers that integrate over the
// stream after the run, when the steady-state window and the totals are
// known: the side camera (camera.hpp) and the laser's optical depth and
// heating (axial_optical_depth.hpp, laser_report.hpp). One recorder serves
// them all, so a run with both keeps the flights once.
//
// Engines report where each grain's free flight starts (on_free_flight); a
// flight ends at the grain's next contact or exit. Its path is the flight
// law's (a parabola) or, under gas drag, the drag law's pieces from its
// anchor state: a pure function of that state and the grain's radius, so the
// walks after the run see the paths the engine followed. The nanoseconds of
// a contact are not kept.
#include <cstdint>
#include <limits>
#include <memory>
#include <unordered_map>
#include <vector>

#include "dedstream/core/vec3.hpp"
#include "dedstream/motion/drag_flight.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/events.hpp"

namespace dedstream::observe {

class FlightRecorder final : public Observer {
public:
    struct Flight {
        std::int64_t grain;
        double t0, t1;
        Vec3 x0, v0;
    };

    explicit FlightRecorder(const motion::FlightLaw& law, std::shared_ptr<const motion::DragFlightLaw> drag = nullptr);

    void on_grain_inserted(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity,
                           double radius_m) override;
    void on_free_flight(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity) override;
    void on_contact_began(const ContactRecord& c) override;
    void on_grain_left(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity) override;

    // After the run: orders the flights by grain, then time (whatever order
    // the engine ended them in), for first_flight.
    void finish();

    // After finish(): grain g's flights are [first_flight(g), first_flight(g + 1)).
    const std::vector<Flight>& flights() const { return flights_; }
    std::size_t first_flight(std::int64_t grain) const { return begin_[static_cast<std::size_t>(grain)]; }
    // Grain numbers run from 0 to grains() - 1; a number never inserted has radius 0 and no entry.
    std::int64_t grains() const { return static_cast<std::int64_t>(radius_.size()); }
    double radius_m(std::int64_t grain) const { return radius_[static_cast<std::size_t>(grain)]; }
    bool entered(std::int64_t grain) const {
        return entry_[static_cast<std::size_t>(grain)] == entry_[static_cast<std::size_t>(grain)];
    }
    double entry_time_s(std::int64_t grain) const { return entry_[static_cast<std::size_t>(grain)]; }
    std::int64_t grains_entered() const { return entered_; }

    const motion::FlightLaw& law() const { return law_; }
    const motion::DragFlightLaw* drag() const { return drag_.get(); }

    // A grain's state along one flight, for walks forward in time.
    class Walker {
    public:
        Walker(const FlightRecorder& owner, const Flight& f);
        motion::FlightState at(double t);  // t non-decreasing from call to call

    private:
        const FlightRecorder& o_;
        const Flight& f_;
        motion::DragPiece piece_;
    };

private:
    void close(std::int64_t grain, double until_s);

    motion::FlightLaw law_;
    std::shared_ptr<const motion::DragFlightLaw> drag_;
    std::vector<double> radius_;  // per grain
    std::vector<double> entry_;   // per grain: its entry time, NaN if never inserted
    std::int64_t entered_ = 0;
    std::unordered_map<std::int64_t, Flight> open_;
    std::vector<Flight> flights_;
    std::vector<std::size_t> begin_;
};

// A recorder of the flights of the grains `keep(g)` accepts, finished: what a
// run of those grains alone would have recorded of them (the laser jackknife's
// brute-force test and bench/laser_errors rebuild the stream without a group).
template <typename Keep>
void replay_flights(const FlightRecorder& from, FlightRecorder& to, Keep&& keep) {
    for (std::int64_t g = 0; g < from.grains(); ++g) {
        if (!from.entered(g) || !keep(g)) continue;
        to.on_grain_inserted(g, from.entry_time_s(g), {}, {}, from.radius_m(g));
        for (std::size_t f = from.first_flight(g); f < from.first_flight(g + 1); ++f) {
            const FlightRecorder::Flight& flight = from.flights()[f];
            to.on_free_flight(g, flight.t0, flight.x0, flight.v0);
            to.on_grain_left(g, flight.t1, {}, {});
        }
    }
    to.finish();
}

}  // namespace dedstream::observe
