#include "beamequip/advice.hpp"

#include <algorithm>
#include <cmath>

#include "beamequip/perturbation.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

namespace {
constexpr double kPi = 3.14159265358979323846;
std::string item_name(int r) { return "equipment[" + std::to_string(r) + "]"; }
}  // namespace

std::vector<std::string> perturbation_advice(const System& system, double tau) {
    std::vector<std::string> out;
    const Eigen::MatrixXd& phi = system.mode_shapes_at_items();
    const Eigen::VectorXd& Om = system.beam_frequencies();
    const double node = kNodeTolerance * std::sqrt(2.0 / (system.beam().rhoA() * system.beam().L()));
    for (int r = 0; r < system.n_equipment(); ++r) {
        const Equipment& e = system.equipment()[r];
        const double w = e.frequency();
        double gmax = 0.0, worst = 0.0, worst_alpha = 0.0, worst_edge = 0.0;
        int imax = 0, iworst = 0;
        for (int i = 0; i < system.n_modes(); ++i) {
            if (std::abs(phi(r, i)) <= node) continue;
            const double g = std::sqrt(e.mass()) * phi(r, i);
            if (g * g > gmax) {
                gmax = g * g;
                imax = i + 1;
            }
            // The tuning rule of perturbation_modes: tuned when |alpha| <= min(tau|g|, alpha_max).
            const double alpha = std::abs(w - Om[i]) / (0.5 * (w + Om[i]));
            const double edge = std::min(tau * std::abs(g), kAlphaMax);
            // detuned but near the threshold: edge/alpha in [2/3, 1)
            if (alpha > edge && alpha <= 1.5 * edge && edge / alpha > worst) {
                worst = edge / alpha;
                iworst = i + 1;
                worst_alpha = alpha;
                worst_edge = edge;
            }
        }
        if (iworst > 0) {
            out.push_back(item_name(r) + " is treated as detuned from beam mode " +
                          std::to_string(iworst) + " with |alpha| = " + format_value(worst_alpha) +
                          ", within 1.5x of the tuning threshold min(tau*gamma^(1/2), 0.343) = " +
                          format_value(worst_edge) +
                          ": the detuned formulas are least accurate there; compare with "
                          "method='exact'");
        }
        if (gmax > kValidatedMassRatio) {
            out.push_back(item_name(r) + " has the effective mass ratio gamma = " +
                          format_value(gmax) + " against beam mode " + std::to_string(imax) +
                          ", beyond " + format_value(kValidatedMassRatio) +
                          ", the largest the validation tables cover (Tables 1-2: tuned "
                          "frequency errors up to 3.2% for mode 1, 7.4% for mode 3 at 0.1); "
                          "compare with method='exact'");
        }
    }
    return out;
}

std::vector<std::string> time_step_advice(const System& system, double dt) {
    std::vector<std::string> out;
    double w_items = system.beam_frequencies()[0];
    for (const auto& e : system.equipment()) w_items = std::max(w_items, e.frequency());
    const double limit = 2.0 * kPi / (kStepsPerPeriod * dt);  // highest resolved frequency
    const double needed = 3.0 * w_items;
    if (needed > limit) {
        out.push_back("dt = " + format_value(dt) + " s gives fewer than " +
                      format_value(kStepsPerPeriod) + " steps per period to modes up to " +
                      format_value(needed) +
                      " rad/s (3x the highest item or fundamental frequency): use dt <= " +
                      format_value(2.0 * kPi / (kStepsPerPeriod * needed)) +
                      " s for period errors below 0.8%");
    }
    return out;
}

std::vector<std::string> truncation_advice(const System& system, const ImpactLoad& load) {
    std::vector<std::string> out;
    double w_items = 0.0;
    for (const auto& e : system.equipment()) w_items = std::max(w_items, e.frequency());
    // The load's rise time max|p| / max|dp/dt| over its sloped pieces (its fastest change; a
    // jump is left to the quasi-static response of the retained modes), or its length when it
    // has no sloped piece (a rectangular pulse).
    const Eigen::VectorXd& t = load.times();
    const Eigen::VectorXd& p = load.values();
    double slope = 0.0;
    for (Eigen::Index k = 1; k < t.size(); ++k) {
        slope = std::max(slope, std::abs(p[k] - p[k - 1]) / (t[k] - t[k - 1]));
    }
    const double pmax = p.cwiseAbs().maxCoeff();
    const double t_min = slope > 0.0 && pmax > 0.0 ? pmax / slope : t[t.size() - 1] - t[0];
    const double needed = std::max(3.0 * w_items, 6.0 * kPi / t_min);
    const double top = system.beam_frequencies()[system.n_modes() - 1];
    if (top < needed) {
        int n = system.n_modes();
        while (system.beam().frequency(n) < needed && n < 100000) ++n;
        out.push_back("n_modes = " + std::to_string(system.n_modes()) +
                      " retains beam modes up to " + format_value(top) +
                      " rad/s, below " + format_value(needed) +
                      " rad/s = max(3x the highest item frequency, 3x 2pi/" +
                      format_value(t_min) + " s, the load's rise time): use n_modes >= " +
                      std::to_string(n));
    }
    return out;
}

}  // namespace beamequip
