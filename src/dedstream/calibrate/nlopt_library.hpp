#pragma once
// NLopt, loaded on first use: only `dedstream calibrate` optimises, so the library does not link libnlopt and
// no other call of dedstream loads it (start-up: docs/performance.md). The functions calibration.cpp calls, by
// their NLopt names, from the shared library the build found (its soname, e.g. libnlopt.so.0, from CMake).
#include <nlopt.h>

namespace dedstream::calibrate {

struct NloptLibrary {
    decltype(&nlopt_create) create;
    decltype(&nlopt_destroy) destroy;
    decltype(&nlopt_set_lower_bounds) set_lower_bounds;
    decltype(&nlopt_set_upper_bounds) set_upper_bounds;
    decltype(&nlopt_set_min_objective) set_min_objective;
    decltype(&nlopt_set_initial_step) set_initial_step;
    decltype(&nlopt_set_xtol_abs) set_xtol_abs;
    decltype(&nlopt_set_maxeval) set_maxeval;
    decltype(&nlopt_optimize) optimize;
    decltype(&nlopt_force_stop) force_stop;
    decltype(&nlopt_algorithm_name) algorithm_name;
};

// NLopt's functions, loaded on the first call (and kept); a std::runtime_error naming the library and why it
// could not be loaded (dlerror's text) otherwise, every call.
const NloptLibrary& nlopt_library();

}  // namespace dedstream::calibrate
