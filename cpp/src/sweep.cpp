#include "beamequip/sweep.hpp"

#include <algorithm>
#include <limits>

#include "beamequip/analysis.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/validate.hpp"
#include "parallel.hpp"

namespace beamequip {

namespace {

// The grid with every empty axis filled by the base item's own value against `mode`.
SweepGrid filled(const SweepGrid& grid, const Equipment& e, const Structure& st, int mode) {
    SweepGrid g = grid;
    if (g.mass_ratio.empty()) {
        const double phi = st.mode_shape(mode, e.x());
        g.mass_ratio = {e.mass() * phi * phi};  // gamma = g^2, g = sqrt(m) phi_l(x)
    }
    if (g.detuning.empty()) g.detuning = {detuning(e.frequency(), st.frequency(mode))};
    if (g.position.empty()) g.position = {e.x()};
    if (g.damping_ratio.empty()) g.damping_ratio = {e.damping_ratio()};
    return g;
}

}  // namespace

std::size_t sweep_size(const SweepGrid& g) {
    return g.mass_ratio.size() * g.detuning.size() * g.position.size() * g.damping_ratio.size();
}

SweepResult sweep(const System& base, const ImpactLoad& load, const SweepGrid& axes,
                  const SweepOptions& options) {
    if (options.item < 0 || options.item >= base.n_equipment()) {
        fail("item", "in [0, " + std::to_string(base.n_equipment()) + ")",
             static_cast<double>(options.item));
    }
    if (options.mode < 0) fail("mode", ">= 1 (or 0: the nearest beam mode)", options.mode);
    SweepOptions o = options;
    const Equipment& swept = base.equipment()[o.item];
    const Structure& st = base.structure();
    if (o.mode == 0) o.mode = st.nearest_mode(swept.frequency());
    if (o.mode > st.mode_count()) {
        fail("mode", "<= " + std::to_string(st.mode_count()) + " (the modes the structure has)",
             static_cast<double>(o.mode));
    }
    const SweepGrid grid = filled(axes, swept, st, o.mode);
    check_peak_methods(o.methods);
    const auto& estimates = estimate_methods();
    require_positive("dt", o.dt);
    require_non_negative("t_end", o.t_end);
    if (o.t_end != 0.0 && o.t_end < o.dt) {
        fail("t_end", "0 (the default window) or >= dt (" + format_value(o.dt) + ")", o.t_end);
    }
    st.check_point("load.x", load.x());
    // Every configuration's item must be constructible: check the whole grid up front so a
    // bad value is reported before threads start.
    for (double g : grid.mass_ratio) require_positive("mass_ratio", g);
    for (double a : grid.detuning) {
        require_finite("detuning", a);
        if (std::abs(a) >= 2.0) fail("detuning", "in (-2, 2)", a);
    }
    for (const Point& x : grid.position) (void)Equipment::tuned(st, o.mode, 0.01, x);
    for (double xi : grid.damping_ratio) require_non_negative("damping_ratio", xi);

    const std::size_t total = sweep_size(grid);
    const std::size_t end = std::min(o.end, total);
    if (o.begin > end) {
        fail("begin", "<= end (" + std::to_string(end) + ")", static_cast<double>(o.begin));
    }
    const std::size_t n = end - o.begin;
    SweepResult out;
    out.axes = grid;
    out.mode = o.mode;
    out.methods = o.methods;
    out.begin = o.begin;
    out.peaks = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n),
                                          static_cast<Eigen::Index>(o.methods.size()),
                                          std::numeric_limits<double>::quiet_NaN());
    out.formula.assign(n, "");
    out.shape = {static_cast<Eigen::Index>(grid.mass_ratio.size()),
                 static_cast<Eigen::Index>(grid.detuning.size()),
                 static_cast<Eigen::Index>(grid.position.size()),
                 static_cast<Eigen::Index>(grid.damping_ratio.size())};

    const std::size_t nA = grid.detuning.size(), nX = grid.position.size(),
                      nZ = grid.damping_ratio.size();
    std::vector<std::vector<Advice>> advice(n);  // per configuration, merged below
    auto evaluate = [&](std::size_t row) {
        const std::size_t c = o.begin + row;
        const std::size_t iz = c % nZ, ix = (c / nZ) % nX, ia = (c / (nZ * nX)) % nA,
                          ig = c / (nZ * nX * nA);
        std::vector<Equipment> items = base.equipment();
        items[o.item] = Equipment::tuned(st, o.mode, grid.mass_ratio[ig],
                                         grid.position[ix], grid.detuning[ia],
                                         grid.damping_ratio[iz]);
        const System s(base.shared_structure(), std::move(items), base.n_modes(),
                       base.beam_damping_ratio());
        AnalysisOptions ao;
        ao.dt = o.dt;
        ao.tuning_threshold = o.tuning_threshold;
        ao.spectrum = o.spectrum;
        std::vector<Advice>& adv = advice[row];
        for (std::size_t j = 0; j < o.methods.size(); ++j) {
            const std::string& method = o.methods[j];
            const bool estimate =
                std::find(estimates.begin(), estimates.end(), method) != estimates.end();
            if (!estimate && !ao.t_end) {
                // one window per configuration for every time-integration method; a default
                // window shorter than dt is refused as peak_response refuses it (it was
                // stretched to one step of dt, a peak of no meaning)
                ao.t_end = o.t_end == 0.0 ? default_t_end(s, load) : o.t_end;
            }
            Advised<PeakResponse> r = peak_response(s, load, method, ao);
            out.peaks(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(j)) =
                r.result.peaks[o.item];
            if (estimate && out.formula[row].empty()) {
                out.formula[row] = r.result.formula[o.item];
            }
            for (auto& a : r.advice) {
                const bool seen = std::any_of(adv.begin(), adv.end(), [&](const Advice& b) {
                    return b.message == a.message;
                });
                if (!seen) adv.push_back(std::move(a));
            }
        }
        if (o.progress) o.progress->fetch_add(1, std::memory_order_relaxed);
    };

    out.complete = detail::parallel_for(n, detail::pool_size(o.threads, n), 1, evaluate, o.cancel);
    for (auto& per : advice) {
        for (auto& a : per) {
            const bool seen = std::any_of(out.advice.begin(), out.advice.end(),
                                          [&](const Advice& b) { return b.message == a.message; });
            if (!seen) out.advice.push_back(std::move(a));
        }
    }
    return out;
}

}  // namespace beamequip
