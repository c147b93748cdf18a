#include "beamequip/advice.hpp"

#include <algorithm>
#include <cmath>

#include "beamequip/perturbation.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

std::vector<Advice> perturbation_advice(const System& system, double tau) {
    std::vector<Advice> out;
    const Structure& st = system.structure();
    const Eigen::MatrixXd& phi = system.mode_shapes_at_items();
    const Eigen::VectorXd& Om = system.beam_frequencies();
    for (int r = 0; r < system.n_equipment(); ++r) {
        const Equipment& e = system.equipment()[r];
        const double w = e.frequency();
        double gmax = 0.0, worst = 0.0, worst_alpha = 0.0, worst_edge = 0.0;
        int imax = 0, iworst = 0;
        for (int i = 0; i < system.n_modes(); ++i) {
            if (st.is_node_value(i + 1, phi(r, i))) continue;
            const double g = std::sqrt(e.mass()) * phi(r, i);
            if (g * g > gmax) {
                gmax = g * g;
                imax = i + 1;
            }
            // the tuning rule of perturbation_modes; detuned but near the threshold:
            // edge/alpha in [2/3, 1)
            const double alpha = std::abs(detuning(w, Om[i]));
            const double edge = tuning_edge(tau, g);
            if (alpha > edge && alpha <= 1.5 * edge && edge / alpha > worst) {
                worst = edge / alpha;
                iworst = i + 1;
                worst_alpha = alpha;
                worst_edge = edge;
            }
        }
        if (iworst > 0) {
            out.push_back({"tuning_threshold", r,
                           item_name(r) + " is treated as detuned from beam mode " +
                               std::to_string(iworst) + " with |alpha| = " +
                               format_value(worst_alpha) +
                               ", within 1.5x of the tuning threshold min(tau*gamma^(1/2), "
                               "0.343) = " +
                               format_value(worst_edge) +
                               ": the detuned formulas are least accurate there; compare with "
                               "method='exact'"});
        }
        if (gmax > kValidatedMassRatio) {
            out.push_back({"mass_ratio", r,
                           item_name(r) + " has the effective mass ratio gamma = " +
                               format_value(gmax) + " against beam mode " + std::to_string(imax) +
                               ", beyond " + format_value(kValidatedMassRatio) +
                               ", the largest the validation tables cover (Tables 1-2: tuned "
                               "frequency errors up to 3.2% for mode 1, 7.4% for mode 3 at "
                               "0.1); compare with method='exact'"});
        }
    }
    return out;
}

std::vector<Advice> damping_advice(const System& system, double tau) {
    std::vector<Advice> out;
    const auto& items = system.equipment();
    // the tuned pairs (the perturbation analysis's, the one definition) only where an item is
    // damped beyond the checks: the common case costs no second analysis
    const bool any = std::any_of(items.begin(), items.end(), [](const Equipment& e) {
        return e.damping_ratio() > kValidatedDamping;
    });
    if (!any) return out;
    int last = -1;  // the pairs come by item, then mode: each item's first is its lowest mode
    for (const TunedPair& p : perturbation_tuned_pairs(system, tau)) {
        const double zeta = items[static_cast<std::size_t>(p.item)].damping_ratio();
        if (p.item == last || !(zeta > kValidatedDamping)) continue;
        last = p.item;
        out.push_back({"damping", p.item,
                       item_name(p.item) + " has the damping ratio " + format_value(zeta) +
                           " and is tuned to beam mode " + std::to_string(p.mode) + ", beyond " +
                           format_value(kValidatedDamping) +
                           ", the largest at which the first-order closed form of a tuned "
                           "pair is checked (it takes damping as small): use "
                           "method='envelope' or compare with method='exact'"});
    }
    return out;
}

std::vector<Advice> time_step_advice(const System& system, double dt) {
    std::vector<Advice> out;
    double w_items = system.beam_frequencies()[0];
    for (const auto& e : system.equipment()) w_items = std::max(w_items, e.frequency());
    const double limit = 2.0 * kPi / (kStepsPerPeriod * dt);  // highest resolved frequency
    const double needed = 3.0 * w_items;
    if (needed > limit) {
        out.push_back({"time_step", -1,
                       "dt = " + format_value(dt) + " s gives fewer than " +
                           format_value(kStepsPerPeriod) + " steps per period to modes up to " +
                           format_value(needed) +
                           " rad/s (3x the highest item or fundamental frequency): use dt <= " +
                           format_value(2.0 * kPi / (kStepsPerPeriod * needed)) +
                           " s for period errors below 0.8%"});
    }
    return out;
}

double rise_time(const ImpactLoad& load) {
    const Eigen::VectorXd& t = load.times();
    const Eigen::VectorXd& p = load.values();
    double slope = 0.0;
    for (Eigen::Index k = 1; k < t.size(); ++k) {
        slope = std::max(slope, std::abs(p[k] - p[k - 1]) / (t[k] - t[k - 1]));
    }
    const double pmax = p.cwiseAbs().maxCoeff();
    return slope > 0.0 && pmax > 0.0 ? pmax / slope : t[t.size() - 1] - t[0];
}

double truncation_frequency(const std::vector<Equipment>& equipment, const ImpactLoad* load) {
    double w_items = 0.0;
    for (const auto& e : equipment) w_items = std::max(w_items, e.frequency());
    double needed = kTruncationFactor * w_items;
    if (load) needed = std::max(needed, kTruncationFactor * 2.0 * kPi / rise_time(*load));
    return needed;
}

namespace {
// The smallest n >= start with Omega_n >= needed (at most the modes the structure has, and
// at most Structure::kMaxModes).
int modes_reaching(const Structure& structure, double needed, int start) {
    return std::max(std::max(start, 1), structure.modes_below(needed) + 1);
}
}  // namespace

int required_n_modes(const Structure& structure, const std::vector<Equipment>& equipment,
                     const ImpactLoad* load) {
    // the points as System checks them (an item or a load off the structure returned a count)
    for (std::size_t r = 0; r < equipment.size(); ++r) {
        const int item = static_cast<int>(r);
        structure.check_point(item_name(item) + ".x", equipment[r].x(), item);
    }
    if (load) structure.check_point("load.x", load->x());
    // a structure given by its modes: every mode it has (its FE model chose them)
    if (structure.bounded()) return structure.mode_count();
    return std::min(modes_reaching(structure, truncation_frequency(equipment, load), 1),
                    Structure::kMaxModes);
}

double truncation_tail(int n) {
    if (n < 1) fail("n", ">= 1", static_cast<double>(n));
    // sum_{i>n} i^-4: 1000 terms summed from the small end, then the rest by its
    // Euler-Maclaurin series 1/(3N^3) + 1/(2N^4) + 2/(3N^5) (next term ~ N^-7 < 1e-21).
    const double N = n + 1001.0;
    double tail = 1.0 / (3.0 * N * N * N) + 1.0 / (2.0 * N * N * N * N) +
                  2.0 / (3.0 * N * N * N * N * N);
    for (int i = n + 1000; i > n; --i) {
        const double x = 1.0 / i;
        tail += x * x * x * x;
    }
    return tail / (kPi * kPi * kPi * kPi / 90.0);  // zeta(4) = pi^4 / 90
}

std::vector<Advice> truncation_advice(const System& system, const ImpactLoad& load) {
    std::vector<Advice> out;
    const double needed = truncation_frequency(system.equipment(), &load);
    const double top = system.beam_frequencies()[system.n_modes() - 1];
    if (top < needed) {
        const Structure& st = system.structure();
        const int n = std::min(modes_reaching(st, needed, system.n_modes()), Structure::kMaxModes);
        const bool short_of_modes = st.bounded() && n > st.mode_count();
        const std::string remedy =
            short_of_modes ? "give the structure modes up to " + format_value(needed) +
                                 " rad/s (it has " + std::to_string(st.mode_count()) + ")"
                           : "use n_modes >= " + std::to_string(n);
        out.push_back({"truncation", -1,
                       "n_modes = " + std::to_string(system.n_modes()) + " retains " +
                           (st.bounded() ? "" : "beam ") + "modes up to " + format_value(top) +
                           " rad/s, below " + format_value(needed) +
                           " rad/s = max(3x the highest item frequency, 3x 2pi/" +
                           format_value(rise_time(load)) + " s, the load's rise time): " +
                           remedy});
    }
    return out;
}

namespace {

// W7: the peak lies within half a period of the dominant pole (largest |share|) from t_end, so
// that a crest after t_end could be larger (a beat cut while it rises peaks at a crest before
// the end, not at the end itself).
bool peaks_at_the_window_end(const EnvelopeEstimate& e) {
    if (!(e.estimate > 0.0)) return false;
    double half_period = 0.0;
    if (e.shares.size() > 0) {
        Eigen::Index j = 0;
        e.shares.cwiseAbs().maxCoeff(&j);
        half_period = kPi / e.frequencies[j];
    }
    return e.t_end - e.time <= std::max(half_period, 1e-9 * e.t_end);
}

}  // namespace

std::vector<Advice> envelope_advice(const std::vector<EnvelopeEstimate>& estimates) {
    std::vector<Advice> out;
    for (const EnvelopeEstimate& e : estimates) {
        if (!e.refined) {
            out.push_back({"envelope", e.item,
                           item_name(e.item) + ": the envelope estimate sums a first-order pole "
                           "that could not be refined to its exact root, so it may be off by "
                           "more than " + format_value(100.0 * kEnvelopeWarning) +
                               "%; compare with modes='exact'"});
        }
        if (e.estimate > 0.0 && e.neglected > kEnvelopeWarning * e.estimate) {
            out.push_back({"envelope", e.item,
                           item_name(e.item) + ": the poles left out of the envelope's phased "
                           "sum may carry up to " +
                               format_value(100.0 * e.neglected / e.estimate) +
                               "% of its estimate; lower the tolerance, or compare with "
                               "method='exact'"});
        }
        if (peaks_at_the_window_end(e)) {
            out.push_back({"window", e.item,
                           item_name(e.item) + ": the envelope estimate peaks within half a "
                           "period of its dominant pole from the end of the window, t_end = " +
                               format_value(e.t_end) +
                               " s; the response may still rise after it (a longer t_end may "
                               "give a larger peak)"});
        }
    }
    return out;
}

std::vector<Advice> spectrum_guard_advice(const std::vector<PeakEstimate>& spectrum,
                                          const std::vector<EnvelopeEstimate>& envelope) {
    std::vector<Advice> out;
    for (std::size_t r = 0; r < spectrum.size() && r < envelope.size(); ++r) {
        const double s = spectrum[r].estimate, e = envelope[r].estimate;
        if (!(e > 0.0)) continue;
        const double d = s / e - 1.0;
        if (std::abs(d) > kSpectrumGuard) {
            out.push_back({"spectrum_vs_envelope", static_cast<int>(r),
                           item_name(static_cast<int>(r)) + ": the estimate of §4 (formula '" +
                               spectrum[r].formula + "') is " + format_value(100.0 * d) +
                               "% from the envelope estimate " + format_value(e) +
                               ", more than " + format_value(100.0 * kSpectrumGuard) +
                               "%: the paper's formula is off here; use method='envelope'"});
        }
    }
    return out;
}

}  // namespace beamequip
