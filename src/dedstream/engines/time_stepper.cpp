#include "dedstream/engines/time_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "dedstream/core/constants.hpp"
#include "dedstream/engines/engine.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/motion/touch_time.hpp"

namespace dedstream::engines {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}

StepperConfig stepper_config(const model::Case& c, std::shared_ptr<const motion::DragFlightLaw> drag) {
    StepperConfig s;
    if (drag) s.body_force = std::make_shared<gas::DragBodyForce>(std::move(drag));
    s.timestep_s = contact::time_step_s(c);
    s.gravity_m_s2 = motion::FlightLaw::of(c).gravity();
    s.law = contact::make_contact_law(c);
    s.contacts_enabled = c.contact.enabled;
    s.density_kg_m3 = c.powder.density_kg_m3;
    s.max_radius_m = model::SizeDistribution::of(c.powder).max_radius_m();
    s.substrate = c.substrate;
    s.wall_material = c.powder;
    return s;
}

TimeStepper::TimeStepper(const StepperConfig& config, observe::Observer& observer)
    : config_(config), observer_(observer), skin_m_(2.0 * config.max_radius_m) {
    grid_.reset(2.0 * config_.max_radius_m + skin_m_, 0);
    if (config_.substrate.enabled())
        wall_.emplace(config_.substrate, config_.wall_material, norm(config_.gravity_m_s2));
}

bool TimeStepper::overlaps_any(const Vec3& p, double r) const {
    if (!config_.contacts_enabled) return false;  // grains pass through each other
    bool hit = false;
    grid_.for_each_near(p, [&](std::uint32_t s) {
        if (!store_.alive[s]) return;
        const double reach = r + store_.radius[s];
        if (norm2(store_.position(s) - p) < reach * reach) hit = true;
    });
    return hit;
}

std::size_t TimeStepper::add_grain(std::int64_t grain_id, const Vec3& position, const Vec3& half_step_velocity,
                                   double radius, const Vec3& spin) {
    const std::size_t slot = store_.append(grain_id, position, half_step_velocity, radius, config_.density_kg_m3);
    store_.spin[slot] = spin;
    ref_x_.push_back(position.x);
    ref_y_.push_back(position.y);
    ref_z_.push_back(position.z);
    slot_of_grain_[grain_id] = slot;
    ++alive_count_;
    add_pairs_of(slot);
    grid_.insert(static_cast<std::uint32_t>(slot), position);
    // Keep buckets at least half empty; the rebuild resizes the table.
    if (store_.size() > grid_.bucket_count() / 2) {
        rebuild_neighbours();  // renumbers slots
        return slot_of(grain_id);
    }
    return slot;
}

void TimeStepper::add_pairs_of(std::size_t slot) {
    const Vec3 p{ref_x_[slot], ref_y_[slot], ref_z_[slot]};
    const double r = store_.radius[slot];
    grid_.for_each_near(p, [&](std::uint32_t s) {
        if (s == slot || !store_.alive[s]) return;
        const double reach = r + store_.radius[s] + skin_m_;
        const Vec3 q{ref_x_[s], ref_y_[s], ref_z_[s]};
        if (norm2(q - p) < reach * reach)
            pairs_.emplace_back(std::min<std::uint32_t>(s, static_cast<std::uint32_t>(slot)),
                                std::max<std::uint32_t>(s, static_cast<std::uint32_t>(slot)));
    });
}

void TimeStepper::rebuild_neighbours() {
    renumber_slots();
    ++rebuilds_;
}

// Compacts the slots (the dead ones dropped) and rebuilds the Verlet list on them.
void TimeStepper::renumber_slots() {
    const std::vector<std::size_t> moved = store_.compact();
    if (wall_) wall_->renumber(moved);
    for (auto& [grain, slot] : slot_of_grain_) slot = moved[slot];
    std::erase_if(slot_of_grain_, [](const auto& kv) { return kv.second == SIZE_MAX; });
    const std::size_t n = store_.size();
    ref_x_.assign(store_.px.begin(), store_.px.end());
    ref_y_.assign(store_.py.begin(), store_.py.end());
    ref_z_.assign(store_.pz.begin(), store_.pz.end());
    grid_.reset(2.0 * config_.max_radius_m + skin_m_, 2 * n);
    pairs_.clear();
    for (std::size_t s = 0; s < n; ++s) {
        // Inserting after the search makes every pair appear once, as (older, newer).
        add_pairs_of(s);
        grid_.insert(static_cast<std::uint32_t>(s), store_.position(s));
    }
    displacement_bound_m_ = 0.0;
}

void TimeStepper::step() {
    released_.clear();
    compute_contact_forces();
    if (wall_) wall_->apply(store_, step_, time_s(), config_.timestep_s, touched_, observer_);
    end_stale_contacts();
    if (wall_) release_from_wall();
    const bool report_motion = observer_.wants_contact_motion();  // the work plane's paths; else skip the bookkeeping
    if (report_motion) collect_contact_movers();
    kick_and_drift();
    ++step_;
    if (report_motion) report_contact_motion();
    if (wall_) remove_landed();
    // Rebuild when grains may have crossed half the skin, or when most slots
    // are dead (a stepper that grains pass through, as in the fast engine).
    if (2.0 * displacement_bound_m_ > skin_m_ || store_.size() > 2 * alive_count_ + 64) rebuild_neighbours();
}

// The grains whose drift this step is contact motion: those with a contact
// force, and those whose last contact ended (their free flight starts after
// this drift). Their positions before the drift are kept.
void TimeStepper::collect_contact_movers() {
    movers_.clear();
    movers_.insert(movers_.end(), touched_.begin(), touched_.end());
    for (const std::int64_t grain : released_)
        if (const auto slot = slot_of_grain(grain)) movers_.push_back(*slot);
    std::sort(movers_.begin(), movers_.end());
    movers_.erase(std::unique(movers_.begin(), movers_.end()), movers_.end());
    mover_start_.clear();
    for (const std::size_t s : movers_) mover_start_.push_back(store_.position(s));
}

void TimeStepper::report_contact_motion() {
    const double t1 = time_s(), t0 = static_cast<double>(step_ - 1) * config_.timestep_s;
    for (std::size_t k = 0; k < movers_.size(); ++k)
        observer_.on_contact_motion(store_.id[movers_[k]], t0, mover_start_[k], t1, store_.position(movers_[k]));
}

// Grains whose wall impact ended with a rebound fly freely again, unless a
// grain contact still holds them.
void TimeStepper::release_from_wall() {
    for (const std::int64_t grain : wall_->released()) {
        const bool still_touching = std::any_of(contacts_.begin(), contacts_.end(), [&](const ActiveContact& c) {
            return c.grain_i == grain || c.grain_j == grain;
        });
        if (!still_touching && std::find(released_.begin(), released_.end(), grain) == released_.end())
            released_.push_back(grain);
    }
}

// Landed and caught grains leave at their landing instant, after this step's drift.
void TimeStepper::remove_landed() {
    landed_.clear();
    for (const SubstrateWall::Landing& l : wall_->landed()) {
        const auto slot = slot_of_grain(l.grain);
        if (!slot) continue;
        remove_grain(*slot);
        observer_.on_grain_left(l.grain, l.time_s, l.position, l.velocity);
        landed_.push_back(l.grain);
    }
}

void TimeStepper::skip_to_step(std::int64_t step) {
    step_ = std::max(step_, step);
    // Empty: drop the dead slots, which every per-step loop (the kick and
    // drift, the box and contact checks) would walk until 64 had gathered;
    // the fast engine's stepper empties and refills thousands of times.
    if (alive_count_ == 0 && store_.size() > 0) renumber_slots();
}

std::optional<std::size_t> TimeStepper::slot_of_grain(std::int64_t grain) const {
    const auto it = slot_of_grain_.find(grain);
    if (it == slot_of_grain_.end() || !store_.alive[it->second]) return std::nullopt;
    return it->second;
}

void TimeStepper::grains_without_contacts(std::vector<std::int64_t>& out) const {
    std::vector<std::uint8_t>& touching = touching_scratch_;
    touching.assign(store_.size(), 0);
    for (const ActiveContact& c : contacts_) {
        touching[slot_of(c.grain_i)] = 1;
        touching[slot_of(c.grain_j)] = 1;
    }
    if (wall_) wall_->for_each_in_contact([&](std::int64_t grain) { touching[slot_of(grain)] = 1; });
    out.clear();
    for (std::size_t s = 0; s < store_.size(); ++s)
        if (store_.alive[s] && !touching[s]) out.push_back(store_.id[s]);
}

// One dispatch on the law per step; the pair loop is compiled for the law.
void TimeStepper::compute_contact_forces() {
    if (!config_.contacts_enabled) return;
    config_.law.visit([this](const auto& law) { compute_contact_forces_with(law); });
}

template <typename Law>
void TimeStepper::compute_contact_forces_with(const Law& law) {
    const double* px = store_.px.data();
    const double* py = store_.py.data();
    const double* pz = store_.pz.data();
    const double* rad = store_.radius.data();
    for (const auto& [a, b] : pairs_) {
        const double dx = px[b] - px[a], dy = py[b] - py[a], dz = pz[b] - pz[a];
        const double reach = rad[a] + rad[b];
        // Dead slots have NaN positions, so this test is false for them.
        if (dx * dx + dy * dy + dz * dz < reach * reach) handle_overlap(law, a, b);
    }
}

template <typename Law>
void TimeStepper::handle_overlap(const Law& law, std::size_t a, std::size_t b) {
    // The lower grain id is always "i": records and the contact normal do not
    // depend on the order in which grains reached the stepper.
    if (store_.id[a] > store_.id[b]) std::swap(a, b);
    const std::uint64_t key = pair_key(store_.id[a], store_.id[b]);
    auto found = contact_index_.find(key);
    const Vec3 xa = store_.position(a), xb = store_.position(b);
    const Vec3 va = store_.velocity(a), vb = store_.velocity(b);
    if (found == contact_index_.end()) {
        // Onset: the overlap appeared during the last drift, when both grains
        // moved on straight lines at va, vb. Locate its exact instant.
        const double reach = store_.radius[a] + store_.radius[b];
        const double back = motion::time_since_touch(xb - xa, vb - va, reach, config_.timestep_s);
        const Vec3 ta = xa - va * back, tb = xb - vb * back;
        ActiveContact c{store_.id[a], store_.id[b], {}, {}, step_};
        c.record.grain_i = c.grain_i;
        c.record.grain_j = c.grain_j;
        c.record.onset_time_s = time_s() - back;
        c.record.point = ta + normalized(tb - ta) * store_.radius[a];
        c.record.velocity_before_i = va;
        c.record.velocity_before_j = vb;
        if (wall_) c.record.rebounded_grains = wall_->has_rebounded(c.grain_i) + wall_->has_rebounded(c.grain_j);
        found = contact_index_.emplace(key, contacts_.size()).first;
        contacts_.push_back(c);
        observer_.on_contact_began(contacts_.back().record);
    }
    ActiveContact& c = contacts_[found->second];
    c.last_step = step_;
    const contact::PairKinematics k{xa,
                                    xb,
                                    va,
                                    vb,
                                    store_.spin[a],
                                    store_.spin[b],
                                    store_.radius[a],
                                    store_.radius[b],
                                    store_.mass(a),
                                    store_.mass(b)};
    const contact::ContactForces f = law.step(c.state, k, config_.timestep_s);
    store_.force[a] += f.force_on_i;
    store_.force[b] -= f.force_on_i;
    store_.torque[a] += f.torque_on_i;
    store_.torque[b] += f.torque_on_j;
    touched_.push_back(a);
    touched_.push_back(b);

    observe::ContactRecord& r = c.record;
    r.max_overlap_m = std::max(r.max_overlap_m, f.overlap);
    r.normal_impulse_n_s += f.normal_force * config_.timestep_s;
    r.tangential_impulse_n_s += (f.force_on_i + c.state.normal * f.normal_force) * config_.timestep_s;
    r.sliding = r.sliding || c.state.sliding;
    ++r.steps;
}

void TimeStepper::end_stale_contacts() {
    for (std::size_t i = 0; i < contacts_.size();) {
        if (contacts_[i].last_step != step_)
            end_contact(i, false);  // swaps the last contact into i
        else
            ++i;
    }
}

void TimeStepper::end_contact(std::size_t index, bool by_exit) {
    ActiveContact& c = contacts_[index];
    const std::size_t a = slot_of(c.grain_i), b = slot_of(c.grain_j);
    const Vec3 xa = store_.position(a), xb = store_.position(b);
    const Vec3 va = store_.velocity(a), vb = store_.velocity(b);
    observe::ContactRecord& r = c.record;
    const std::int64_t grain_i = c.grain_i, grain_j = c.grain_j;
    double back = 0.0;
    if (!by_exit)  // the pair separated during the last drift: find the instant
        back = motion::time_since_separation(xb - xa, vb - va, store_.radius[a] + store_.radius[b], config_.timestep_s);
    r.end_time_s = time_s() - back;
    r.velocity_after_i = va;
    r.velocity_after_j = vb;
    r.spin_after_i = store_.spin[a];
    r.spin_after_j = store_.spin[b];
    r.ended_by_exit = by_exit;
    observer_.on_contact_ended(r);

    contact_index_.erase(pair_key(c.grain_i, c.grain_j));
    if (index + 1 != contacts_.size()) {
        contacts_[index] = contacts_.back();
        contact_index_[pair_key(contacts_[index].grain_i, contacts_[index].grain_j)] = index;
    }
    contacts_.pop_back();
    if (by_exit) return;
    for (const std::int64_t grain : {grain_i, grain_j}) {
        const bool still_touching = std::any_of(contacts_.begin(), contacts_.end(), [&](const ActiveContact& other) {
            return other.grain_i == grain || other.grain_j == grain;
        });
        if (!still_touching && !(wall_ && wall_->in_contact(grain))) released_.push_back(grain);
    }
}

void TimeStepper::remove_grain(std::size_t slot) {
    const std::int64_t grain = store_.id[slot];
    if (wall_) wall_->forget(grain, store_, slot, time_s(), observer_);
    for (std::size_t i = 0; i < contacts_.size();) {
        if (contacts_[i].grain_i == grain || contacts_[i].grain_j == grain)
            end_contact(i, true);
        else
            ++i;
    }
    store_.alive[slot] = 0;
    store_.set_position(slot, {nan, nan, nan});
    store_.set_velocity(slot, {});
    --alive_count_;
}

void TimeStepper::kick_and_drift() {
    const double dt = config_.timestep_s;
    // Contact kicks, only for the few grains in contact. (A slot listed twice
    // finds its force already zeroed the second time.)
    for (std::size_t s : touched_) {
        const Vec3 dv = store_.force[s] * (store_.inv_mass[s] * dt);
        store_.vx[s] += dv.x;
        store_.vy[s] += dv.y;
        store_.vz[s] += dv.z;
        store_.spin[s] += store_.torque[s] * (store_.inv_inertia[s] * dt);
        store_.force[s] = {};
        store_.torque[s] = {};
    }
    touched_.clear();
    if (config_.body_force) config_.body_force->kick(store_, time_s(), dt);

    // Gravity kick and drift for everyone: a streaming, vectorisable loop.
    const std::size_t n = store_.size();
    double* px = store_.px.data();
    double* py = store_.py.data();
    double* pz = store_.pz.data();
    double* vx = store_.vx.data();
    double* vy = store_.vy.data();
    double* vz = store_.vz.data();
    const double gx = config_.gravity_m_s2.x * dt, gy = config_.gravity_m_s2.y * dt, gz = config_.gravity_m_s2.z * dt;
    double vmax2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        vx[i] += gx;
        vy[i] += gy;
        vz[i] += gz;
        px[i] += vx[i] * dt;
        py[i] += vy[i] * dt;
        pz[i] += vz[i] * dt;
        const double v2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
        vmax2 = v2 > vmax2 ? v2 : vmax2;
    }
    displacement_bound_m_ += std::sqrt(vmax2) * dt;
}

}  // namespace dedstream::engines
