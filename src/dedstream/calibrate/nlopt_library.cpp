#include "dedstream/calibrate/nlopt_library.hpp"

#include <dlfcn.h>

#include <mutex>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#ifndef DEDSTREAM_NLOPT_SONAME
#define DEDSTREAM_NLOPT_SONAME "libnlopt.so.0"
#endif

namespace dedstream::calibrate {

namespace {

struct Loaded {
    NloptLibrary api{};
    std::string error;  // empty when loaded
};

template <typename Function>
void bind(void* handle, const char* name, Function& slot, std::string& error) {
    slot = reinterpret_cast<Function>(dlsym(handle, name));
    if (!slot && error.empty()) error = fmt::format("{} has no {}", DEDSTREAM_NLOPT_SONAME, name);
}

Loaded load() {
    Loaded out;
    void* handle = dlopen(DEDSTREAM_NLOPT_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
        const char* why = dlerror();
        out.error = why ? why : "dlopen failed";
        return out;
    }
    NloptLibrary& a = out.api;
    bind(handle, "nlopt_create", a.create, out.error);
    bind(handle, "nlopt_destroy", a.destroy, out.error);
    bind(handle, "nlopt_set_lower_bounds", a.set_lower_bounds, out.error);
    bind(handle, "nlopt_set_upper_bounds", a.set_upper_bounds, out.error);
    bind(handle, "nlopt_set_min_objective", a.set_min_objective, out.error);
    bind(handle, "nlopt_set_initial_step", a.set_initial_step, out.error);
    bind(handle, "nlopt_set_xtol_abs", a.set_xtol_abs, out.error);
    bind(handle, "nlopt_set_maxeval", a.set_maxeval, out.error);
    bind(handle, "nlopt_optimize", a.optimize, out.error);
    bind(handle, "nlopt_force_stop", a.force_stop, out.error);
    bind(handle, "nlopt_algorithm_name", a.algorithm_name, out.error);
    return out;  // the handle stays open: the functions are used until the program ends
}

}  // namespace

const NloptLibrary& nlopt_library() {
    static const Loaded loaded = load();  // thread-safe, once
    if (!loaded.error.empty())
        throw std::runtime_error(fmt::format("calibrate needs the optimiser NLopt ({}; Debian: libnlopt0): {}",
                                             DEDSTREAM_NLOPT_SONAME, loaded.error));
    return loaded.api;
}

}  // namespace dedstream::calibrate
