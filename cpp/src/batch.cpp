#include "beamequip/batch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "beamequip/analysis.hpp"
#include "beamequip/validate.hpp"
#include "parallel.hpp"

namespace beamequip {

namespace {

// The fields of Variations in the order of variation_parameters().
constexpr std::vector<double> Variations::*kColumns[] = {
    &Variations::frequency,      &Variations::damping_ratio, &Variations::mass,
    &Variations::position,       &Variations::load_amplitude, &Variations::load_duration,
    &Variations::load_position};

std::string indexed(const char* name, std::size_t k) {
    return std::string(name) + "[" + std::to_string(k) + "]";
}

// Value k of a column, or the base value when the column is empty.
double value_or(const std::vector<double>& column, std::size_t k, double base) {
    return column.empty() ? base : column[k];
}

bool item_varies(const Variations& v) {
    return !v.frequency.empty() || !v.damping_ratio.empty() || !v.mass.empty();
}

}  // namespace

const std::vector<std::string>& variation_parameters() {
    static const std::vector<std::string> names{"frequency",      "damping_ratio",
                                                "mass",           "position",
                                                "load_amplitude", "load_duration",
                                                "load_position"};
    return names;
}

const std::vector<double>& variation(const Variations& v, const std::string& name) {
    const auto& names = variation_parameters();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
        std::string listed;
        for (const auto& n : names) listed += (listed.empty() ? "'" : ", '") + n + "'";
        fail("vary", "a mapping with keys among " + listed, "'" + name + "'");
    }
    return v.*kColumns[it - names.begin()];
}

std::vector<double>& variation(Variations& v, const std::string& name) {
    return const_cast<std::vector<double>&>(variation(static_cast<const Variations&>(v), name));
}

std::size_t batch_size(const Variations& v) {
    std::size_t n = 0;
    const std::string* first = nullptr;
    const auto& names = variation_parameters();
    for (std::size_t j = 0; j < names.size(); ++j) {
        const std::size_t len = (v.*kColumns[j]).size();
        if (len == 0) continue;
        if (first == nullptr) {
            n = len;
            first = &names[j];
        } else if (len != n) {
            fail(names[j], "of the length of " + *first + " (" + std::to_string(n) + ")",
                 static_cast<double>(len));
        }
    }
    return n;
}

double load_amplitude(const ImpactLoad& load) {
    const Eigen::VectorXd& p = load.values();
    Eigen::Index k = 0;
    for (Eigen::Index j = 1; j < p.size(); ++j) {
        if (std::abs(p[j]) > std::abs(p[k])) k = j;
    }
    return p[k];
}

Equipment placed(const Equipment& item, const Point& x) {
    return Equipment(item.mass(), item.stiffness(), item.damping(), x);
}

ImpactLoad placed(const ImpactLoad& load, const Point& x) {
    return ImpactLoad(load.times(), load.values(), x, load.kind());
}

void check_variations(const System& base, const ImpactLoad& load, const Variations& v, int item,
                      std::size_t first_index) {
    const int m = base.n_equipment();
    if (item < 0 || item >= m) {
        fail("item", "in [0, " + std::to_string(m) + ") (the items of the system)",
             static_cast<double>(item));
    }
    const std::size_t n = batch_size(v);
    const Structure& st = base.structure();  // varied positions are coordinates along a beam
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t s = first_index + k;
        if (!v.frequency.empty()) require_positive(indexed("frequency", s), v.frequency[k]);
        if (!v.damping_ratio.empty()) {
            require_non_negative(indexed("damping_ratio", s), v.damping_ratio[k]);
        }
        if (!v.mass.empty()) require_positive(indexed("mass", s), v.mass[k]);
        if (!v.position.empty()) st.check_point(indexed("position", s), v.position[k]);
        if (!v.load_amplitude.empty()) {
            require_finite(indexed("load_amplitude", s), v.load_amplitude[k]);
        }
        if (!v.load_duration.empty()) {
            require_positive(indexed("load_duration", s), v.load_duration[k]);
        }
        if (!v.load_position.empty()) {
            st.check_point(indexed("load_position", s), v.load_position[k]);
        }
    }
    if (!v.load_amplitude.empty() && load_amplitude(load) == 0.0) {
        fail("load_amplitude", "varied only for a load that is not zero everywhere",
             "a load of amplitude 0");
    }
    if (v.load_position.empty()) st.check_point("load.x", load.x());
}

std::pair<System, ImpactLoad> configuration(const System& base, const ImpactLoad& load,
                                            const Variations& v, int item, std::size_t k) {
    std::vector<Equipment> items = base.equipment();
    const Equipment& e = items[static_cast<std::size_t>(item)];
    const Point x = v.position.empty() ? e.x() : Point(v.position[k]);
    if (item_varies(v)) {
        items[static_cast<std::size_t>(item)] = Equipment::from_frequency(
            value_or(v.mass, k, e.mass()), value_or(v.frequency, k, e.frequency()),
            value_or(v.damping_ratio, k, e.damping_ratio()), x);
    } else if (!v.position.empty()) {
        items[static_cast<std::size_t>(item)] = placed(e, x);
    }
    System s(base.shared_structure(), std::move(items), base.n_modes(), base.beam_damping_ratio());

    Eigen::VectorXd t = load.times(), p = load.values();
    if (!v.load_amplitude.empty()) p *= v.load_amplitude[k] / load_amplitude(load);
    if (!v.load_duration.empty()) t *= v.load_duration[k] / load.duration();
    ImpactLoad l(std::move(t), std::move(p), load.x(), load.kind());
    if (!v.load_position.empty()) l = placed(l, v.load_position[k]);
    return {std::move(s), std::move(l)};
}

BatchResult evaluate_batch(const System& base, const ImpactLoad& load, const Variations& v,
                           const BatchOptions& o) {
    check_variations(base, load, v, o.item, o.first_index);
    check_peak_methods(o.methods);
    require_positive("dt", o.dt);
    if (o.t_end) {
        require_positive("t_end", *o.t_end);
        if (*o.t_end < o.dt) fail("t_end", ">= dt (" + format_value(o.dt) + ")", *o.t_end);
    }
    const std::size_t n = batch_size(v);
    BatchResult out;
    out.methods = o.methods;
    out.peaks = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(n),
                                          static_cast<Eigen::Index>(o.methods.size()),
                                          std::numeric_limits<double>::quiet_NaN());
    out.evaluated.assign(n, 0);
    std::vector<std::vector<Advice>> advice(n);  // per configuration, merged below

    AnalysisOptions ao;
    ao.dt = o.dt;
    ao.t_end = o.t_end;
    ao.tuning_threshold = o.tuning_threshold;
    ao.spectrum = o.spectrum;
    auto evaluate = [&](std::size_t k) {
        try {
            const auto [s, l] = configuration(base, load, v, o.item, k);
            std::vector<Advice>& adv = advice[k];
            for (std::size_t j = 0; j < o.methods.size(); ++j) {
                Advised<PeakResponse> r = peak_response(s, l, o.methods[j], ao);
                out.peaks(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) =
                    r.result.peaks[o.item];
                for (auto& a : r.advice) {
                    const bool seen = std::any_of(adv.begin(), adv.end(), [&](const Advice& b) {
                        return b.message == a.message;
                    });
                    if (!seen) adv.push_back(std::move(a));
                }
            }
        } catch (const InvalidArgument& e) {
            throw InvalidArgument("sample[" + std::to_string(o.first_index + k) + "]." +
                                      e.parameter(),
                                  e.requirement(), e.value(), e.number(), e.item());
        }
        out.evaluated[k] = 1;
        if (o.progress) o.progress->fetch_add(1, std::memory_order_relaxed);
    };
    out.complete = detail::parallel_for(n, detail::pool_size(o.threads, n), 1, evaluate, o.cancel);

    for (auto& per : advice) {
        if (!per.empty()) ++out.advised;
        for (auto& a : per) {
            if (out.advice.size() >= kBatchAdviceKept) break;
            const bool seen = std::any_of(out.advice.begin(), out.advice.end(),
                                          [&](const Advice& b) { return b.message == a.message; });
            if (!seen) out.advice.push_back(std::move(a));
        }
    }
    return out;
}

}  // namespace beamequip
