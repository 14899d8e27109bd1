#pragma once
// The reference time stepping: YADE's NewtonIntegrator (leapfrog with
// half-step velocities, no damping) around the case's contact law (the
// paper's Cundall-Strack law by default), with a Verlet neighbour list over a
// hashed cell grid.
//
// One step k (time t_k = k dt):
//   1. for every neighbour pair that overlaps at x_k: contact law -> F, T
//      (a new overlap is a contact onset; an old contact that no longer
//      overlaps has ended: both are reported with their exact instants);
//   2. kick: v += (F/m + g) dt, w += T/I dt (and a body force's kick, if any);
//   3. drift: x += v dt.
// Between contacts this is the exact parabola: with v stored at half steps,
// x_{k+1} = x_k + v(t_k + dt/2) dt holds exactly for uniform gravity.
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <memory>
#include "dedstream/contact/contact_law.hpp"
#include "dedstream/core/grain_store.hpp"
#include "dedstream/engines/neighbour_grid.hpp"
#include "dedstream/engines/substrate_wall.hpp"
#include "dedstream/model/case.hpp"

#include "dedstream/motion/body_force.hpp"
#include "dedstream/motion/drag_flight.hpp"
#include "dedstream/observe/events.hpp"

namespace dedstream::engines {

struct StepperConfig {
    double timestep_s = 0.0;
    Vec3 gravity_m_s2;  // uniform, on every grain
    // Further smooth forces on every grain (none in the paper's model; the gas drag).
    std::shared_ptr<const motion::BodyForce> body_force;
    // The contact law between any two grains (one material per run).
    contact::ContactLaw law = contact::CundallStrack(model::Powder{});
    bool contacts_enabled = true;  // false: grains pass through each other
    double density_kg_m3 = 0.0;
    double max_radius_m = 0.0;  // sets the neighbour-list cell size and skin
    // The work piece (off unless substrate.standoff > 0) and the material its
    // contact law takes the wall's stiffness from.
    model::Substrate substrate;
    model::Powder wall_material;
};

// The stepper settings of a stream case: the case's material, dt and gravity,
// and the drag of its gas (`drag`, built once by the engine: gas::drag_law_of).
StepperConfig stepper_config(const model::Case& c, std::shared_ptr<const motion::DragFlightLaw> drag = nullptr);

class TimeStepper {
public:
    TimeStepper(const StepperConfig& config, observe::Observer& observer);

    std::int64_t step_index() const { return step_; }
    double time_s() const { return static_cast<double>(step_) * config_.timestep_s; }
    double timestep_s() const { return config_.timestep_s; }
    const GrainStore& grains() const { return store_; }
    std::size_t grains_in_flight() const { return alive_count_; }
    std::int64_t neighbour_rebuilds() const { return rebuilds_; }
    std::size_t active_contacts() const { return contacts_.size(); }

    // True if a sphere at p of radius r would overlap a grain in flight.
    bool overlaps_any(const Vec3& p, double r) const;
    // Adds a grain at the current step: position at t_k, velocity at t_k - dt/2,
    // and its spin (which no force changes between contacts).
    std::size_t add_grain(std::int64_t grain_id, const Vec3& position, const Vec3& half_step_velocity, double radius,
                          const Vec3& spin = {});
    // Removes a grain (it left the domain); its open contacts end at time_s().
    void remove_grain(std::size_t slot);
    // Advances one step.
    void step();
    // Jumps to a later step without integrating: only valid with no grain in
    // flight (the slots of grains gone are dropped then).
    void skip_to_step(std::int64_t step);
    // The slot of a grain in flight, if it is here.
    std::optional<std::size_t> slot_of_grain(std::int64_t grain) const;
    // Grains in flight that are in no contact (after the last step's force loop).
    // Into `out` (cleared first): no allocation once `out` and the marks have
    // grown, as the fast engine asks after every step.
    void grains_without_contacts(std::vector<std::int64_t>& out) const;
    // Grains whose last open contact ended during the last step (not by exit).
    const std::vector<std::int64_t>& released_in_last_step() const { return released_; }
    // Grains that landed on (or were caught by) the work piece in the last
    // step: removed, and reported as gone at their landing instant.
    const std::vector<std::int64_t>& landed_in_last_step() const { return landed_; }

private:
    struct ActiveContact {
        std::int64_t grain_i, grain_j;
        contact::ContactState state;
        observe::ContactRecord record;
        std::int64_t last_step;
    };

    void compute_contact_forces();
    template <typename Law>
    void compute_contact_forces_with(const Law& law);
    template <typename Law>
    void handle_overlap(const Law& law, std::size_t a, std::size_t b);
    void end_stale_contacts();
    void end_contact(std::size_t index, bool by_exit);
    void kick_and_drift();
    void collect_contact_movers();
    void report_contact_motion();
    void rebuild_neighbours();
    void renumber_slots();
    void release_from_wall();
    void remove_landed();
    void add_pairs_of(std::size_t slot);
    static std::uint64_t pair_key(std::int64_t i, std::int64_t j) {
        return (static_cast<std::uint64_t>(i) << 32) ^ static_cast<std::uint64_t>(j);
    }
    std::size_t slot_of(std::int64_t grain) const { return slot_of_grain_.at(grain); }

    StepperConfig config_;
    observe::Observer& observer_;
    GrainStore store_;
    std::size_t alive_count_ = 0;
    std::int64_t step_ = 0;

    // Verlet list: pairs within (r_i + r_j + skin) at their reference positions.
    double skin_m_;
    std::vector<double> ref_x_, ref_y_, ref_z_;
    NeighbourGrid grid_;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
    double displacement_bound_m_ = 0.0;  // max distance any grain moved since the last rebuild
    std::int64_t rebuilds_ = 0;

    std::vector<ActiveContact> contacts_;
    std::unordered_map<std::uint64_t, std::size_t> contact_index_;
    std::unordered_map<std::int64_t, std::size_t> slot_of_grain_;
    std::vector<std::size_t> touched_;  // slots that received a contact force this step
    std::vector<std::int64_t> released_;
    std::optional<SubstrateWall> wall_;  // the work piece, when there is one
    std::vector<std::int64_t> landed_;
    std::vector<std::size_t> movers_;                     // slots whose drift this step is contact motion
    std::vector<Vec3> mover_start_;                       // their positions before it
    mutable std::vector<std::uint8_t> touching_scratch_;  // grains_without_contacts' marks, kept to reuse
};

}  // namespace dedstream::engines
