#include "beamequip/sweep.hpp"

#include <algorithm>

#include "beamequip/advice.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/newmark.hpp"
#include "beamequip/propagator.hpp"
#include "beamequip/validate.hpp"
#include "parallel.hpp"

namespace beamequip {

namespace {

enum class Method { spectrum, exact, newmark };

Method parse_method(const std::string& s) {
    if (s == "spectrum") return Method::spectrum;
    if (s == "exact") return Method::exact;
    if (s == "newmark") return Method::newmark;
    throw std::invalid_argument("methods must contain only 'spectrum', 'exact', 'newmark', got '" +
                                s + "'");
}

void require_list(const char* name, const std::vector<double>& v) {
    if (v.empty()) fail(name, "a non-empty list", "an empty list");
}

}  // namespace

std::size_t sweep_size(const SweepGrid& g) {
    return g.mass_ratio.size() * g.detuning.size() * g.position.size() * g.damping_ratio.size();
}

// Defined in peak.cpp: the spectrum estimate of one item (formula returned through `formula`).
double spectrum_peak_of_item(const System& system, const ImpactLoad& load, int item,
                             double tuning_threshold, const std::string& spectrum,
                             std::string& formula);

SweepResult sweep(const System& base, const ImpactLoad& load, const SweepGrid& grid,
                  const SweepOptions& o) {
    require_list("mass_ratio", grid.mass_ratio);
    require_list("detuning", grid.detuning);
    require_list("position", grid.position);
    require_list("damping_ratio", grid.damping_ratio);
    if (o.item < 0 || o.item >= base.n_equipment()) {
        fail("item", "in [0, " + std::to_string(base.n_equipment()) + ")",
             static_cast<double>(o.item));
    }
    if (o.mode < 1) fail("mode", ">= 1", static_cast<double>(o.mode));
    if (o.methods.empty()) fail("methods", "a non-empty list", "an empty list");
    std::vector<Method> methods;
    for (const auto& s : o.methods) methods.push_back(parse_method(s));
    require_positive("dt", o.dt);
    require_non_negative("t_end", o.t_end);
    if (o.t_end != 0.0 && o.t_end < o.dt) {
        fail("t_end", "0 (the default window) or >= dt (" + format_value(o.dt) + ")", o.t_end);
    }
    require_in_beam("load.x", load.x(), base.beam().L());
    // Every configuration's item must be constructible: check the whole grid up front so a
    // bad value is reported before threads start.
    for (double g : grid.mass_ratio) require_positive("mass_ratio", g);
    for (double a : grid.detuning) {
        require_finite("detuning", a);
        if (std::abs(a) >= 2.0) fail("detuning", "in (-2, 2)", a);
    }
    for (double x : grid.position) (void)Equipment::tuned(base.beam(), o.mode, 0.01, x);
    for (double xi : grid.damping_ratio) require_non_negative("damping_ratio", xi);

    const std::size_t n = sweep_size(grid);
    SweepResult out;
    out.methods = o.methods;
    out.peaks = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n),
                                      static_cast<Eigen::Index>(methods.size()));
    out.formula.assign(n, "");
    out.shape = {static_cast<Eigen::Index>(grid.mass_ratio.size()),
                 static_cast<Eigen::Index>(grid.detuning.size()),
                 static_cast<Eigen::Index>(grid.position.size()),
                 static_cast<Eigen::Index>(grid.damping_ratio.size())};

    const std::size_t nA = grid.detuning.size(), nX = grid.position.size(),
                      nZ = grid.damping_ratio.size();
    std::vector<std::vector<std::string>> advice(n);  // per configuration, merged below
    auto evaluate = [&](std::size_t c) {
        const std::size_t iz = c % nZ, ix = (c / nZ) % nX, ia = (c / (nZ * nX)) % nA,
                          ig = c / (nZ * nX * nA);
        std::vector<Equipment> items = base.equipment();
        items[o.item] = Equipment::tuned(base.beam(), o.mode, grid.mass_ratio[ig],
                                         grid.position[ix], grid.detuning[ia],
                                         grid.damping_ratio[iz]);
        const System s(base.beam(), std::move(items), base.n_modes(), base.beam_damping_ratio());
        double t_end = o.t_end;
        std::vector<std::string>& adv = advice[c];
        auto add = [&adv](std::vector<std::string> more) {
            for (auto& msg : more) {
                if (std::find(adv.begin(), adv.end(), msg) == adv.end()) adv.push_back(std::move(msg));
            }
        };
        add(truncation_advice(s, load));
        for (std::size_t j = 0; j < methods.size(); ++j) {
            double peak = 0.0;
            switch (methods[j]) {
                case Method::spectrum:
                    peak = spectrum_peak_of_item(s, load, o.item, o.tuning_threshold, o.spectrum,
                                                 out.formula[c]);
                    add(perturbation_advice(s, o.tuning_threshold));
                    break;
                case Method::exact:
                    if (t_end == 0.0) t_end = default_t_end(s, load);
                    peak = exact_peak(s, load, o.dt, std::max(t_end, o.dt))[o.item];
                    add(time_step_advice(s, o.dt));
                    break;
                case Method::newmark: {
                    if (t_end == 0.0) t_end = default_t_end(s, load);
                    NewmarkOptions no;
                    no.dt = o.dt;
                    no.t_end = std::max(t_end, o.dt);
                    peak = newmark_peak(s, load, no)[o.item];
                    add(time_step_advice(s, o.dt));
                    break;
                }
            }
            out.peaks(static_cast<Eigen::Index>(c), static_cast<Eigen::Index>(j)) = peak;
        }
        if (o.progress) o.progress->fetch_add(1, std::memory_order_relaxed);
    };

    detail::parallel_for(n, detail::pool_size(o.threads, n), 1, evaluate);
    for (auto& per : advice) {
        for (auto& msg : per) {
            if (std::find(out.advice.begin(), out.advice.end(), msg) == out.advice.end()) {
                out.advice.push_back(std::move(msg));
            }
        }
    }
    return out;
}

}  // namespace beamequip
