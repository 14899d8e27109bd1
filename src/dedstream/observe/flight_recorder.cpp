#include "dedstream/observe/flight_recorder.hpp"

#include <algorithm>

namespace dedstream::observe {

FlightRecorder::FlightRecorder(const motion::FlightLaw& law, std::shared_ptr<const motion::DragFlightLaw> drag)
    : law_(law), drag_(std::move(drag)) {}

void FlightRecorder::on_grain_inserted(std::int64_t grain, double time_s, const Vec3&, const Vec3&, double radius_m) {
    const auto g = static_cast<std::size_t>(grain);
    if (g >= radius_.size()) {
        radius_.resize(g + 1, 0.0);
        entry_.resize(g + 1, std::numeric_limits<double>::quiet_NaN());
    }
    if (!entered(grain)) ++entered_;
    radius_[g] = radius_m;
    entry_[g] = time_s;
}

void FlightRecorder::on_free_flight(std::int64_t grain, double time_s, const Vec3& position, const Vec3& velocity) {
    close(grain, time_s);
    open_[grain] = {grain, time_s, time_s, position, velocity};
}

void FlightRecorder::on_contact_began(const ContactRecord& c) {
    close(c.grain_i, c.onset_time_s);
    close(c.grain_j, c.onset_time_s);
}

void FlightRecorder::on_grain_left(std::int64_t grain, double time_s, const Vec3&, const Vec3&) {
    close(grain, time_s);
}

void FlightRecorder::close(std::int64_t grain, double until_s) {
    const auto it = open_.find(grain);
    if (it == open_.end()) return;
    Flight f = it->second;
    open_.erase(it);
    f.t1 = until_s;
    if (f.t1 > f.t0) flights_.push_back(f);
}

void FlightRecorder::finish() {
    // A grain's flights start at rising times (each ends where the next starts, and only flights of some length
    // are kept), so this order is total.
    std::stable_sort(flights_.begin(), flights_.end(), [](const Flight& a, const Flight& b) {
        return a.grain != b.grain ? a.grain < b.grain : a.t0 < b.t0;
    });
    begin_.assign(radius_.size() + 1, flights_.size());
    for (std::size_t k = flights_.size(); k-- > 0;) begin_[static_cast<std::size_t>(flights_[k].grain)] = k;
    for (std::size_t g = radius_.size(); g-- > 0;) begin_[g] = std::min(begin_[g], begin_[g + 1]);
}

FlightRecorder::Walker::Walker(const FlightRecorder& owner, const Flight& f) : o_(owner), f_(f) {
    if (o_.drag_) piece_ = o_.drag_->first_piece(f.t0, f.x0, f.v0, o_.radius_m(f.grain));
}

motion::FlightState FlightRecorder::Walker::at(double t) {
    if (!o_.drag_) return o_.law_.advance(f_.x0, f_.v0, t - f_.t0);
    while (piece_.t1() < t) piece_ = o_.drag_->next_piece(piece_);
    return {o_.drag_->position(piece_, t), o_.drag_->velocity(piece_, t)};
}

}  // namespace dedstream::observe
