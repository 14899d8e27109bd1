#pragma once
// What the laser does in the powder stream, from the grains' time-averaged
// shadow (AxialOpticalDepth) and their own paths: the shadowed intensity at
// each stand-off, the power that reaches it, the power the grains above it
// absorbed and scattered, and every grain's temperature and melt fraction
// where it first crosses each stand-off (the heating integrated along its
// free flights; a contact lasts nanoseconds, through which a grain keeps its
// enthalpy).
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "dedstream/model/case.hpp"
#include "dedstream/motion/drag_flight.hpp"
#include "dedstream/observe/axial_optical_depth.hpp"
#include "dedstream/observe/grain_heating.hpp"
#include "dedstream/observe/laser_beam.hpp"

namespace dedstream::observe {

struct Percentiles {
    double mean = 0, p10 = 0, p50 = 0, p90 = 0;  // NaN without grains
};

inline constexpr double no_laser_error = std::numeric_limits<double>::quiet_NaN();

struct LaserPlane {
    double z_m = 0;
    double power_w = 0;                  // P(s) = integral of I e^-tau over the plane
    double attenuation = 0;              // 1 - P(s) / P0
    double extinct_w = 0;                // what the grains above s took out of the beam (Q pi r^2 I, time-averaged)
    double absorbed_w = 0;               // of which absorbed (A pi r^2 I)
    double scattered_w = 0;              // and scattered ((Q - A) pi r^2 I)
    std::vector<double> intensity_w_m2;  // the shadowed map, pixels x pixels, row-major (y, then x)
    double pixel_scale = 1;              // w(s) / w0: the map's pixel is this times the report's
    std::int64_t grains = 0;             // grains that crossed s
    Percentiles temperature_k;           // over them, mass-weighted
    double melted_mass_fraction = 0;     // their mass-weighted melt fraction
    std::vector<double> class_melted_mass_fraction;  // per size class, when classes are given

    // The delete-a-group jackknife's standard errors (NaN with fewer than two
    // groups, or a leave-one-out value not finite): the shadow's measures from
    // each group's own optical depth at the plane, the grains' from their
    // crossings (docs/theory/laser.md).
    double attenuation_se = no_laser_error, power_se_w = no_laser_error;
    double extinct_se_w = no_laser_error, absorbed_se_w = no_laser_error, scattered_se_w = no_laser_error;
    Percentiles temperature_se_k{no_laser_error, no_laser_error, no_laser_error, no_laser_error};
    double melted_mass_fraction_se = no_laser_error;
    // The measures without each group in turn (what the errors are made of).
    struct LeaveOneOut {
        std::vector<double> attenuation, extinct_w, melted_mass_fraction;
        std::vector<Percentiles> temperature_k;
    };
    LeaveOneOut leave_one_out;
};

// The groups of consecutive grain numbers the laser's jackknife leaves out in turn (as the camera's).
inline constexpr int laser_jackknife_groups = 10;

struct LaserReport {
    double power_w = 0;
    int groups = 0;  // the jackknife's (0 or 1: no errors)
    int pixels = 0;
    double pixel_m = 0;
    std::vector<LaserPlane> planes;  // per stand-off
    // (P0 - P(s) - extinct) / P0 at the deepest stand-off.
    double energy_balance = 0;
    // Per stand-off, per grain: at its first downward crossing (NaN: none).
    std::vector<std::vector<double>> crossing_temperature_k, crossing_melt_fraction;
    // At the waist; at a plane, times its pixel_scale.
    double pixel_centre_m(int i) const { return (static_cast<double>(i) + 0.5 - 0.5 * pixels) * pixel_m; }
};

// The grid and sampling a case's laser measure uses: pixels along the beam's
// rays, of a tenth of its narrowest radius in the domain there (5 to 50 um;
// at most 400 a side), over its extent 2 w; layers of 0.1 mm; samples half a
// pixel apart at the grains' speed; the jackknife's groups' optical depth at
// the stand-offs.
AxialOpticalDepth::Settings laser_depth_settings(const model::Case& c, double grain_speed_m_s);

// `grain_class`: per grain, its size class (nullptr: none), `classes` their count.
LaserReport make_laser_report(const model::Case& c, const AxialOpticalDepth& depth,
                              const std::shared_ptr<const motion::DragFlightLaw>& drag,
                              const std::vector<int>* grain_class = nullptr, std::size_t classes = 0);

}  // namespace dedstream::observe
