#include "dedstream/calibrate/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "dedstream/calibrate/nlopt_library.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/io/toml_input.hpp"
#include "dedstream/simulation.hpp"

namespace dedstream::calibrate {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// A measure the model cannot give at some trial (no grain crosses its plane)
// counts as this many sigmas off: large, finite, so that the optimiser turns back.
constexpr double missing_pull = 100.0;

std::string values_text(const std::vector<FitKey>& fits, const std::vector<double>& x) {
    std::string text;
    for (std::size_t i = 0; i < fits.size(); ++i)
        text += fmt::format("{}{} = {:.6g}", i == 0 ? "" : ", ", fits[i].key, x[i]);
    return text;
}

bool is_waist(QuantityKind k) { return k == QuantityKind::waist_z || k == QuantityKind::waist_d86; }

// The planes and melt pools the measurements name, in order of first appearance.
struct Layout {
    std::vector<double> standoffs_mm, pools_mm;
    bool caustic = false;  // a waist or a camera width is measured
    bool camera = false;
    std::size_t standoff(double z) const {
        return static_cast<std::size_t>(std::find(standoffs_mm.begin(), standoffs_mm.end(), z) - standoffs_mm.begin());
    }
    std::size_t pool(double d) const {
        return static_cast<std::size_t>(std::find(pools_mm.begin(), pools_mm.end(), d) - pools_mm.begin());
    }
};

Layout layout_of(const std::vector<Measurement>& measured) {
    Layout l;
    for (const Measurement& m : measured) {
        const QuantityKind k = m.quantity.kind;
        if (is_waist(k) || k == QuantityKind::camera_width) l.caustic = true;
        if (k == QuantityKind::camera_width) l.camera = true;
        if ((k == QuantityKind::plane || k == QuantityKind::catchment) && l.standoff(*m.z_mm) == l.standoffs_mm.size())
            l.standoffs_mm.push_back(*m.z_mm);
        if (k == QuantityKind::catchment && l.pool(*m.melt_pool_mm) == l.pools_mm.size())
            l.pools_mm.push_back(*m.melt_pool_mm);
    }
    return l;
}

toml::array number_array(const std::vector<double>& v) {
    toml::array a;
    for (double x : v) a.push_back(x);
    return a;
}

// The user's table with the fitted values (what case.toml and every check build from).
toml::table with_values(const toml::table& base, const std::vector<FitKey>& fits, const std::vector<double>& x) {
    toml::table t = base;
    for (std::size_t i = 0; i < fits.size(); ++i) io::assign_key(t, fits[i].key, toml::value<double>(x[i]));
    return t;
}

// The case one evaluation runs: the measured planes as stand-offs, the seed.
model::Case evaluation_case(const Problem& p, const Layout& l, const std::vector<double>& x, std::uint64_t seed) {
    toml::table t = with_values(p.table, p.fits, x);
    if (!l.standoffs_mm.empty()) io::assign_key(t, "domain.standoffs_mm", number_array(l.standoffs_mm));
    if (!l.pools_mm.empty()) io::assign_key(t, "observe.melt_pool_diameters_mm", number_array(l.pools_mm));
    // The caustic's 80 planes cost time; without a waist or camera measured nothing reads them.
    if (!l.caustic) io::assign_key(t, "observe.caustic_step_mm", toml::value<double>(0.0));
    io::assign_key(t, "run.seed", toml::value<std::int64_t>(static_cast<std::int64_t>(seed)));
    try {
        model::Case c = io::build_case(t);
        // A measured camera width needs the camera's image (the output "camera"), not its files.
        auto& outputs = c.observe.outputs;
        if (l.camera && std::find(outputs.begin(), outputs.end(), "camera") == outputs.end())
            outputs.push_back("camera");
        return c;
    } catch (const io::CaseError& e) {
        throw io::CaseError(
            fmt::format("calibrate: the case at {} is refused: {} (allowed: --fit ranges within "
                        "which the case is valid)",
                        values_text(p.fits, x), e.what()));
    }
}

double mm(double m) { return m / units::mm; }

std::vector<ModelValue> extract(const Problem& p, const Layout& l, const RunResult& r) {
    std::optional<nlohmann::ordered_json> summary;
    std::vector<ModelValue> out;
    for (const Measurement& m : p.measured) {
        ModelValue v;
        switch (m.quantity.kind) {
            case QuantityKind::plane: {
                const auto& w = r.stream.work_plane.at(l.standoff(*m.z_mm)).measures;
                v = {observe::in_unit(w.value, m.quantity.measure),
                     observe::in_unit(w.standard_error, m.quantity.measure)};
                break;
            }
            case QuantityKind::catchment: {
                const auto& w = r.stream.work_plane.at(l.standoff(*m.z_mm)).measures;
                const std::size_t k = l.pool(*m.melt_pool_mm);
                v = {w.value.catchment.at(k), w.standard_error.catchment.at(k)};
                break;
            }
            case QuantityKind::waist_z:
            case QuantityKind::waist_d86: {
                const observe::CausticReport& c = r.stream.caustic;
                const bool z = m.quantity.kind == QuantityKind::waist_z;
                if (c.waist.outside_domain && !c.z_m.empty()) {
                    // The stream narrows beyond the domain: its edge plane, uncertain by a plane's spacing,
                    // keeps chi2 continuous and leads the fit back inside.
                    const std::size_t k = c.waist.plane;
                    v = {mm(z ? c.z_m[k] : c.d86_m[k]), mm(r.case_.observe.caustic_step_m)};
                } else {
                    v = {mm(z ? c.waist.z_m : c.waist.d86_m),
                         mm(z ? c.waist.z_standard_error_m : c.waist.d86_standard_error_m)};
                }
                break;
            }
            case QuantityKind::camera_width: {
                if (!summary) summary = io::summary_json(r);
                const std::optional<ModelValue> w = camera_width(*summary, *m.z_mm);
                if (!w) {
                    std::string others;
                    for (const Quantity& q : quantities())
                        if (q.kind != QuantityKind::camera_width)
                            others += fmt::format("{}{}", others.empty() ? "" : ", ", q.name);
                    throw io::CaseError(fmt::format(
                        "{}: width14_mm needs the camera's widths (summary.json's camera.width14_mm), which this "
                        "build's runs do not give (allowed here: {})",
                        m.origin, others));
                }
                v = *w;
                break;
            }
        }
        out.push_back(v);
    }
    return out;
}

struct Evaluation {
    double chi2 = 0.0;
    std::vector<double> pulls;
    std::vector<ModelValue> model;
};

Evaluation score(const Problem& p, const std::vector<ModelValue>& model) {
    Evaluation e;
    e.model = model;
    for (std::size_t k = 0; k < p.measured.size(); ++k) {
        const Measurement& m = p.measured[k];
        const double se = std::isfinite(model[k].standard_error) ? model[k].standard_error : 0.0;
        const double sigma = std::sqrt(m.standard_error * m.standard_error + se * se);
        const double pull = std::isfinite(model[k].value) ? (model[k].value - m.value) / sigma : missing_pull;
        e.pulls.push_back(pull);
        e.chi2 += pull * pull;
    }
    return e;
}

// Runs the evaluations, counts them and reports each.
class Objective {
public:
    Objective(const Problem& p, const Settings& s) : p_(p), s_(s), layout_(layout_of(p.measured)) {}
    Evaluation operator()(const std::vector<double>& x, std::uint64_t seed, std::string_view stage) {
        const model::Case c = evaluation_case(p_, layout_, x, seed);
        RunOptions o;
        o.keep_contacts = false;
        const RunResult r = run_case(c, o);
        Evaluation e = score(p_, extract(p_, layout_, r));
        ++count_;
        if (s_.progress) s_.progress(Progress{stage, count_, e.chi2, x});
        return e;
    }
    int count() const { return count_; }
    const Layout& layout() const { return layout_; }

private:
    const Problem& p_;
    const Settings& s_;
    Layout layout_;
    int count_ = 0;
};

struct FitOutcome {
    std::vector<double> x;
    Evaluation best;
    int evaluations = 0;
    std::string stopped;
};

// One bounded fit by BOBYQA in the keys' ranges scaled to [0, 1].
FitOutcome fit(Objective& objective, const Problem& p, const Settings& s, std::vector<double> start,
               const std::vector<double>& initial_step, std::uint64_t seed, std::string_view stage) {
    const unsigned n = static_cast<unsigned>(p.fits.size());
    struct State {
        Objective* objective;
        const Problem* p;
        std::uint64_t seed;
        std::string_view stage;
        FitOutcome out;
        bool have = false;
        std::exception_ptr error;
        nlopt_opt opt = nullptr;
    } state{&objective, &p, seed, stage, {}, false, nullptr, nullptr};
    struct Call {
        static double f(unsigned, const double* u, double*, void* data) {
            auto* st = static_cast<State*>(data);
            try {
                std::vector<double> x(st->p->fits.size());
                for (std::size_t i = 0; i < x.size(); ++i)
                    x[i] = st->p->fits[i].lo + u[i] * (st->p->fits[i].hi - st->p->fits[i].lo);
                Evaluation e = (*st->objective)(x, st->seed, st->stage);
                ++st->out.evaluations;
                if (!st->have || e.chi2 < st->out.best.chi2) {
                    st->out.best = e;
                    st->out.x = x;
                    st->have = true;
                }
                return e.chi2;
            } catch (...) {
                // An exception must not cross NLopt's C frames: keep it, stop, rethrow after.
                st->error = std::current_exception();
                nlopt_library().force_stop(st->opt);
                return std::numeric_limits<double>::max();
            }
        }
    };
    const NloptLibrary& nlopt = nlopt_library();
    nlopt_opt opt = nlopt.create(NLOPT_LN_BOBYQA, n);
    state.opt = opt;
    std::vector<double> lb(n, 0.0), ub(n, 1.0), tol(n, s.x_tolerance), u(n);
    for (unsigned i = 0; i < n; ++i)
        u[i] = std::clamp((start[i] - p.fits[i].lo) / (p.fits[i].hi - p.fits[i].lo), 0.0, 1.0);
    nlopt.set_lower_bounds(opt, lb.data());
    nlopt.set_upper_bounds(opt, ub.data());
    nlopt.set_min_objective(opt, &Call::f, &state);
    nlopt.set_initial_step(opt, initial_step.data());
    nlopt.set_xtol_abs(opt, tol.data());
    nlopt.set_maxeval(opt, s.max_evaluations);
    double minimum = 0.0;
    const nlopt_result result = nlopt.optimize(opt, u.data(), &minimum);
    nlopt.destroy(opt);
    if (state.error) std::rethrow_exception(state.error);
    if (result < 0 || !state.have)
        throw std::runtime_error(fmt::format("calibrate: NLopt's BOBYQA failed (code {})", static_cast<int>(result)));
    state.out.stopped = result == NLOPT_MAXEVAL_REACHED ? "max_evaluations" : "converged";
    return state.out;
}

// The inverse of a small symmetric matrix, and whether it is positive definite (Cholesky).
bool invert_positive_definite(const std::vector<std::vector<double>>& a, std::vector<std::vector<double>>& inverse) {
    const std::size_t n = a.size();
    std::vector<std::vector<double>> l(n, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j <= i; ++j) {
            double s = a[i][j];
            for (std::size_t k = 0; k < j; ++k) s -= l[i][k] * l[j][k];
            if (i == j) {
                if (!(s > 0)) return false;
                l[i][i] = std::sqrt(s);
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    // inverse = L^-T L^-1, column by column.
    inverse.assign(n, std::vector<double>(n, 0.0));
    for (std::size_t c = 0; c < n; ++c) {
        std::vector<double> y(n, 0.0), x(n, 0.0);
        for (std::size_t i = 0; i < n; ++i) {
            double s = i == c ? 1.0 : 0.0;
            for (std::size_t k = 0; k < i; ++k) s -= l[i][k] * y[k];
            y[i] = s / l[i][i];
        }
        for (std::size_t i = n; i-- > 0;) {
            double s = y[i];
            for (std::size_t k = i + 1; k < n; ++k) s -= l[k][i] * x[k];
            x[i] = s / l[i][i];
        }
        for (std::size_t i = 0; i < n; ++i) inverse[i][c] = x[i];
    }
    return true;
}

bool inside_key_range(const FitKey& f, double x) {
    const io::KeyDecl* k = io::find_key(f.key);
    io::Range r = *k->range;
    r.zero_means = {};
    return r.contains(x);
}

struct Curvature {
    std::vector<double> step;
    std::vector<bool> rough;  // per key: chi2's roughness, not its bowl, set the rise over the step
    std::vector<std::vector<double>> hessian, covariance;
    std::string method;
};

// chi2's curvature at the minimum x0 by finite differences. Each key's step
// starts at 2 % of its range and doubles or halves until chi2 rises by 2 to
// 12 over it (the 1-sigma contour is a rise of 1, the 2-sigma one 4): above
// the roughness that common random numbers leave (contacts that come and go
// as a key changes), and still inside the quadratic bowl. A step beyond the
// key's allowed values is taken on the other side only.
Curvature curvature(Objective& objective, const Problem& p, const std::vector<double>& x0, const Evaluation& e0,
                    std::uint64_t seed) {
    const std::size_t n = p.fits.size();
    const double f0 = e0.chi2;
    Curvature c;
    c.step.assign(n, 0.0);
    c.hessian.assign(n, std::vector<double>(n, 0.0));
    std::vector<int> side(n, 0);  // 0: central; +1 / -1: one-sided
    std::vector<Evaluation> plus(n), minus(n), plus2(n);
    auto at = [&](std::size_t i, double d) {
        std::vector<double> x = x0;
        x[i] += d;
        return x;
    };
    std::vector<std::vector<double>> jacobian(p.measured.size(), std::vector<double>(n, 0.0));
    c.rough.assign(n, false);
    for (std::size_t i = 0; i < n; ++i) {
        double h = 0.02 * (p.fits[i].hi - p.fits[i].lo);
        // The attempt before a halving of the step, to go back to.
        struct Attempt {
            double h = 0.0, rise = 0.0, hessian = 0.0;
            int side = 0;
            Evaluation plus, minus, plus2;
        };
        std::optional<Attempt> before_halving;
        for (int attempt = 0; attempt < 8; ++attempt) {
            const bool up = inside_key_range(p.fits[i], x0[i] + h), down = inside_key_range(p.fits[i], x0[i] - h);
            double rise = 0.0;
            if (up && down) {
                side[i] = 0;
                plus[i] = objective(at(i, h), seed, "curvature");
                minus[i] = objective(at(i, -h), seed, "curvature");
                c.hessian[i][i] = (plus[i].chi2 + minus[i].chi2 - 2 * f0) / (h * h);
            } else {
                side[i] = up ? 1 : -1;
                if (!up && !inside_key_range(p.fits[i], x0[i] - 2 * h)) {
                    h /= 2;
                    continue;
                }
                plus[i] = objective(at(i, side[i] * h), seed, "curvature");
                plus2[i] = objective(at(i, 2 * side[i] * h), seed, "curvature");
                c.hessian[i][i] = (plus2[i].chi2 - 2 * plus[i].chi2 + f0) / (h * h);
            }
            rise = c.hessian[i][i] * h * h / 2;
            c.step[i] = h;
            if (before_halving && rise > before_halving->rise / 2) {
                // Halving the step did not shrink the rise as a parabola's (by 4): chi2's roughness at the
                // minimum (a misfit's large pulls move with every contact that comes or goes), not its bowl,
                // sets the rise, and smaller steps would only make the curvature larger and the standard
                // error smaller without meaning. The larger step sees more of the bowl.
                const Attempt& b = *before_halving;
                h = c.step[i] = b.h;
                c.hessian[i][i] = b.hessian;
                side[i] = b.side;
                plus[i] = b.plus;
                minus[i] = b.minus;
                plus2[i] = b.plus2;
                c.rough[i] = true;
                break;
            }
            if (attempt == 7) break;
            if (rise < 2) {
                before_halving.reset();
                h *= 2;
            } else if (rise > 12) {
                before_halving = Attempt{h, rise, c.hessian[i][i], side[i], plus[i], minus[i], plus2[i]};
                h /= 2;
            } else {
                break;
            }
        }
        for (std::size_t k = 0; k < p.measured.size(); ++k)
            jacobian[k][i] = side[i] == 0 ? (plus[i].pulls[k] - minus[i].pulls[k]) / (2 * c.step[i])
                                          : side[i] * (-3 * e0.pulls[k] + 4 * plus[i].pulls[k] - plus2[i].pulls[k]) /
                                                (2 * c.step[i]);
    }
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            const double hi = c.step[i], hj = c.step[j];
            double hij = 0.0;
            if (side[i] == 0 && side[j] == 0) {
                auto f = [&](double si, double sj) {
                    std::vector<double> x = x0;
                    x[i] += si * hi;
                    x[j] += sj * hj;
                    return objective(x, seed, "curvature").chi2;
                };
                hij = (f(1, 1) - f(1, -1) - f(-1, 1) + f(-1, -1)) / (4 * hi * hj);
            } else {
                const double si = side[i] == 0 ? 1.0 : side[i], sj = side[j] == 0 ? 1.0 : side[j];
                std::vector<double> x = x0;
                x[i] += si * hi;
                x[j] += sj * hj;
                const double fij = objective(x, seed, "curvature").chi2;
                hij = (fij - plus[i].chi2 - plus[j].chi2 + f0) / (si * hi * sj * hj);
            }
            c.hessian[i][j] = c.hessian[j][i] = hij;
        }
    std::vector<std::vector<double>> inverse;
    if (invert_positive_definite(c.hessian, inverse)) {
        c.method = "hessian";
        c.covariance = inverse;
        for (auto& row : c.covariance)
            for (double& v : row) v *= 2;  // chi2 = -2 ln L: cov = (H / 2)^-1
        return c;
    }
    // Not positive definite (a rough or flat chi2): J^T J of the pulls' slopes, positive semi-definite.
    std::vector<std::vector<double>> jtj(n, std::vector<double>(n, 0.0));
    for (const auto& row : jacobian)
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j) jtj[i][j] += row[i] * row[j];
    c.method = "gauss_newton";
    if (!invert_positive_definite(jtj, c.covariance)) c.covariance.assign(n, std::vector<double>(n, nan));
    return c;
}

std::vector<Residual> residuals(const Problem& p, const Evaluation& e) {
    std::vector<Residual> out;
    for (std::size_t k = 0; k < p.measured.size(); ++k) {
        Residual r;
        r.measured = p.measured[k];
        r.model = e.model[k].value;
        r.model_standard_error = e.model[k].standard_error;
        const double se = std::isfinite(r.model_standard_error) ? r.model_standard_error : 0.0;
        r.sigma = std::sqrt(r.measured.standard_error * r.measured.standard_error + se * se);
        r.pull = e.pulls[k];
        out.push_back(r);
    }
    return out;
}

// The key's value in a case, when it is a number (a preset name such as "medium" is not).
std::optional<double> current_number(const FitKey& f, const model::Case& c) {
    const std::string text = io::find_key(f.key)->current(c);
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

}  // namespace

FitKey parse_fit(std::string_view text, const model::Case& c) {
    const std::string allowed = "KEY=LO:HI, a number key of `dedstream keys` and LO < HI within its range";
    const auto eq = text.find('=');
    if (eq == std::string_view::npos)
        throw io::CaseError(fmt::format("invalid --fit {}: no '=' (allowed: {})", io::clipped(text), allowed));
    FitKey f;
    f.key = std::string(text.substr(0, eq));
    const io::KeyDecl* k = io::find_key(f.key);
    if (!k)
        throw io::CaseError(fmt::format("invalid --fit {}: unknown key {} (allowed: {})", io::clipped(text),
                                        io::clipped(f.key), allowed));
    if ((k->type != io::ValueType::number && k->type != io::ValueType::number_or_choice) || !k->range)
        throw io::CaseError(fmt::format(
            "invalid --fit {}: {} is {} (allowed: a number key; the fit varies values continuously, so integers, "
            "choices, lists and texts cannot be fitted)",
            io::clipped(text), f.key, io::to_string(k->type)));
    if (!k->scope.always() && !k->scope.holds(c))
        throw io::CaseError(fmt::format(
            "invalid --fit {}: {} has no effect in this case (it applies {}; allowed: a key that changes the run)",
            io::clipped(text), f.key, k->scope.text));
    const std::string_view bounds = text.substr(eq + 1);
    const auto colon = bounds.find(':');
    auto number = [](std::string_view s) -> std::optional<double> {
        const std::string t(s);
        char* end = nullptr;
        const double v = std::strtod(t.c_str(), &end);
        if (t.empty() || end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
        return v;
    };
    const auto lo = colon == std::string_view::npos ? std::nullopt : number(bounds.substr(0, colon));
    const auto hi = colon == std::string_view::npos ? std::nullopt : number(bounds.substr(colon + 1));
    if (!lo || !hi || !(*lo < *hi))
        throw io::CaseError(
            fmt::format("invalid --fit {}: bounds '{}' (allowed: LO:HI, two numbers in {} with LO < HI)",
                        io::clipped(text), io::clipped(bounds),
                        k->unit.words.empty() ? "the key's unit" : k->unit.words));
    io::Range r = *k->range;
    r.zero_means = {};  // a fit spans an interval: the extra 0 of "0 (none) or ..." is not in it
    if (!r.contains(*lo) || !r.contains(*hi))
        throw io::CaseError(
            fmt::format("invalid --fit {}: {} lies outside {}'s range (allowed: LO and HI with {})", io::clipped(text),
                        r.contains(*lo) ? io::short_number(*hi) : io::short_number(*lo), f.key, r.text()));
    f.lo = *lo;
    f.hi = *hi;
    return f;
}

std::optional<ModelValue> camera_width(const nlohmann::ordered_json& summary, double z_mm) {
    const auto camera = summary.find("camera");
    if (camera == summary.end() || !camera->is_object()) return std::nullopt;
    const auto widths = camera->find("width14_mm");
    if (widths == camera->end() || !widths->is_object() || widths->empty()) return std::nullopt;
    const auto errors = camera->find("width14_standard_error_mm");
    std::vector<std::pair<double, ModelValue>> rows;
    for (const auto& [z, w] : widths->items()) {
        ModelValue v{w.is_number() ? w.get<double>() : nan, 0.0};
        if (errors != camera->end() && errors->contains(z) && (*errors)[z].is_number())
            v.standard_error = (*errors)[z].get<double>();
        rows.emplace_back(std::strtod(z.c_str(), nullptr), v);
    }
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (z_mm <= rows.front().first) return rows.front().second;
    if (z_mm >= rows.back().first) return rows.back().second;
    for (std::size_t k = 1; k < rows.size(); ++k)
        if (z_mm <= rows[k].first) {
            const double t = (z_mm - rows[k - 1].first) / (rows[k].first - rows[k - 1].first);
            const ModelValue& a = rows[k - 1].second;
            const ModelValue& b = rows[k].second;
            return ModelValue{a.value + t * (b.value - a.value),
                              a.standard_error + t * (b.standard_error - a.standard_error)};
        }
    return rows.back().second;
}

std::vector<ModelValue> model_values(const Problem& problem, const std::vector<double>& values, std::uint64_t seed) {
    const Layout l = layout_of(problem.measured);
    RunOptions o;
    o.keep_contacts = false;
    return extract(problem, l, run_case(evaluation_case(problem, l, values, seed), o));
}

Calibration calibrate(const Problem& p, const Settings& s) {
    const auto start_time = std::chrono::steady_clock::now();
    if (p.fits.empty()) throw io::CaseError("calibrate: no --fit (allowed: at least one --fit KEY=LO:HI)");
    if (p.measured.size() < p.fits.size())
        throw io::CaseError(fmt::format(
            "calibrate: {} measurements for {} fitted keys (allowed: at least as many measurements as keys)",
            p.measured.size(), p.fits.size()));
    const model::Case user = io::build_case(p.table);
    Objective objective(p, s);
    // Every value at the ranges' ends must make a valid case before the first run.
    for (std::size_t i = 0; i < p.fits.size(); ++i)
        for (double end : {p.fits[i].lo, p.fits[i].hi}) {
            std::vector<double> x;
            for (const FitKey& f : p.fits) x.push_back((f.lo + f.hi) / 2);
            x[i] = end;
            (void)evaluation_case(p, objective.layout(), x, s.seed);
        }
    const std::size_t n = p.fits.size();
    std::vector<double> start(n), step(n, 0.25);
    for (std::size_t i = 0; i < n; ++i) {
        const std::optional<double> v = current_number(p.fits[i], user);
        start[i] = v && *v >= p.fits[i].lo && *v <= p.fits[i].hi ? *v : (p.fits[i].lo + p.fits[i].hi) / 2;
    }
    Calibration out;
    out.seed = s.seed;
    out.algorithm = nlopt_library().algorithm_name(NLOPT_LN_BOBYQA);
    const FitOutcome best = fit(objective, p, s, start, step, s.seed, "fit");
    out.fit_evaluations = best.evaluations;
    out.stopped = best.stopped;
    out.chi2 = best.best.chi2;
    out.dof = static_cast<int>(p.measured.size()) - static_cast<int>(n);
    out.residuals = residuals(p, best.best);
    const Curvature c = curvature(objective, p, best.x, best.best, s.seed);
    out.curvature = c.method;
    out.step = c.step;
    out.rough_curvature = c.rough;
    out.hessian = c.hessian;
    out.covariance = c.covariance;
    for (std::size_t i = 0; i < n; ++i) {
        FittedKey f;
        f.fit = p.fits[i];
        f.value = best.x[i];
        f.standard_error = std::sqrt(c.covariance[i][i]);
        const double tol = s.x_tolerance * (p.fits[i].hi - p.fits[i].lo);
        f.at_bound = best.x[i] <= p.fits[i].lo + tol || best.x[i] >= p.fits[i].hi - tol;
        out.fitted.push_back(f);
    }
    if (s.second_seed) {
        // From the first minimum, over a trust region of about two standard errors.
        std::vector<double> check_step(n);
        for (std::size_t i = 0; i < n; ++i) {
            const double range = p.fits[i].hi - p.fits[i].lo;
            const double se = out.fitted[i].standard_error;
            check_step[i] = std::clamp(std::isfinite(se) ? 2 * se / range : 0.25, 5 * s.x_tolerance, 0.25);
        }
        const FitOutcome again = fit(objective, p, s, best.x, check_step, s.check_seed, "second seed");
        out.second_seed = SecondSeed{s.check_seed, again.x, again.best.chi2, again.evaluations};
    }
    out.evaluations = objective.count();
    out.calibrated = io::build_case(with_values(p.table, p.fits, best.x));
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
    return out;
}

Prepared prepare(const Request& request) {
    Prepared out;
    toml::table table = request.case_file.empty() ? toml::table{} : io::read_case_file(request.case_file);
    io::apply_overrides(table, request.sets);
    const model::Case c = io::build_case(table);
    out.problem.table = std::move(table);
    if (request.measured_file.empty())
        throw io::CaseError(
            "calibrate: no --measured FILE (allowed: a CSV of quantity,z_mm,melt_pool_mm,value,"
            "standard_error)");
    out.problem.measured = read_measured_file(request.measured_file, c);
    if (request.fits.empty()) throw io::CaseError("calibrate: no --fit (allowed: at least one --fit KEY=LO:HI)");
    for (const std::string& text : request.fits) {
        FitKey f = parse_fit(text, c);
        for (const FitKey& g : out.problem.fits)
            if (g.key == f.key)
                throw io::CaseError(
                    fmt::format("invalid --fit {}: {} is fitted twice (allowed: each key once)", text, f.key));
        out.problem.fits.push_back(std::move(f));
    }
    if (request.seeds.size() > 2)
        throw io::CaseError(
            fmt::format("invalid --seeds: {} seeds (allowed: one, the fit's, or two: the fit's and "
                        "the second-seed check's)",
                        request.seeds.size()));
    for (std::int64_t seed : request.seeds)
        if (seed < 0)
            throw io::CaseError(fmt::format("invalid --seeds: {} (allowed: integers from 0 to {})", seed,
                                            std::numeric_limits<std::int64_t>::max()));
    out.settings.seed = request.seeds.empty() ? c.run.seed : static_cast<std::uint64_t>(request.seeds[0]);
    out.settings.check_seed =
        request.seeds.size() == 2 ? static_cast<std::uint64_t>(request.seeds[1]) : out.settings.seed + 1;
    if (out.settings.check_seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
        out.settings.check_seed = 0;
    out.settings.second_seed = request.seeds.size() != 1;
    if (request.seeds.size() == 2 && request.seeds[0] == request.seeds[1])
        throw io::CaseError(fmt::format("invalid --seeds: {} twice (allowed: two different seeds)", request.seeds[0]));
    if (request.max_evaluations < 1 || request.max_evaluations > 100000)
        throw io::CaseError(fmt::format("invalid --max-evaluations: {} (allowed: an integer from 1 to 100000)",
                                        request.max_evaluations));
    out.settings.max_evaluations = request.max_evaluations;
    out.out = request.out;
    if (out.out) io::prepare_output_directory(*out.out, "--out");
    return out;
}

nlohmann::ordered_json calibration_json(const Calibration& c) {
    using json = nlohmann::ordered_json;
    auto number = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
    json j;
    json fitted = json::object();
    for (std::size_t i = 0; i < c.fitted.size(); ++i) {
        const FittedKey& f = c.fitted[i];
        json one;
        one["value"] = f.value;
        one["standard_error"] = number(f.standard_error);
        one["lo"] = f.fit.lo;
        one["hi"] = f.fit.hi;
        one["at_bound"] = f.at_bound;
        fitted[f.fit.key] = one;
    }
    j["fitted"] = fitted;
    j["chi2"] = c.chi2;
    j["dof"] = c.dof;
    j["chi2_per_dof"] = c.dof > 0 ? json(c.chi2 / c.dof) : json(nullptr);
    j["seed"] = c.seed;
    j["algorithm"] = c.algorithm;
    j["stopped"] = c.stopped;
    j["fit_evaluations"] = c.fit_evaluations;
    j["evaluations"] = c.evaluations;
    j["wall_seconds"] = c.wall_seconds;
    json curvature;
    curvature["method"] = c.curvature;
    json keys = json::array(), steps = json::array(), hessian = json::array(), covariance = json::array();
    for (std::size_t i = 0; i < c.fitted.size(); ++i) {
        keys.push_back(c.fitted[i].fit.key);
        steps.push_back(c.step[i]);
        json h = json::array(), v = json::array();
        for (std::size_t k = 0; k < c.fitted.size(); ++k) {
            h.push_back(number(c.hessian[i][k]));
            v.push_back(number(c.covariance[i][k]));
        }
        hessian.push_back(h);
        covariance.push_back(v);
    }
    curvature["keys"] = keys;
    curvature["step"] = steps;
    json rough = json::array();
    for (std::size_t i = 0; i < c.fitted.size(); ++i)
        rough.push_back(i < c.rough_curvature.size() && c.rough_curvature[i]);
    curvature["rough"] = rough;
    curvature["hessian"] = hessian;
    curvature["covariance"] = covariance;
    j["curvature"] = curvature;
    json residuals = json::array();
    for (const Residual& r : c.residuals) {
        json one;
        one["quantity"] = r.measured.quantity.name;
        one["z_mm"] = r.measured.z_mm ? json(*r.measured.z_mm) : json(nullptr);
        one["melt_pool_mm"] = r.measured.melt_pool_mm ? json(*r.measured.melt_pool_mm) : json(nullptr);
        one["value"] = r.measured.value;
        one["standard_error"] = r.measured.standard_error;
        one["model"] = number(r.model);
        one["model_standard_error"] = number(r.model_standard_error);
        one["sigma"] = r.sigma;
        one["pull"] = r.pull;
        residuals.push_back(one);
    }
    j["residuals"] = residuals;
    if (c.second_seed) {
        const SecondSeed& s = *c.second_seed;
        json check;
        check["seed"] = s.seed;
        json values = json::object();
        for (std::size_t i = 0; i < c.fitted.size(); ++i) {
            const FittedKey& f = c.fitted[i];
            json one;
            one["value"] = s.values[i];
            one["shift"] = s.values[i] - f.value;
            one["shift_in_standard_errors"] = number((s.values[i] - f.value) / f.standard_error);
            values[f.fit.key] = one;
        }
        check["fitted"] = values;
        check["chi2"] = s.chi2;
        check["evaluations"] = s.evaluations;
        j["second_seed"] = check;
    } else {
        j["second_seed"] = nullptr;
    }
    return j;
}

void write_calibration(const std::filesystem::path& dir, const Calibration& c) {
    std::filesystem::create_directories(dir);
    io::write_file_atomically(dir / "case.toml", io::case_to_toml(c.calibrated));
    io::write_file_atomically(dir / "calibration.json", calibration_json(c).dump(2) + "\n");
}

}  // namespace dedstream::calibrate
