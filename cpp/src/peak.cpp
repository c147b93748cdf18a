#include "beamequip/peak.hpp"

#include <cmath>
#include <limits>

#include "beamequip/spectrum.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

namespace {

// arctan(x)/x, with its limit 1 at x = 0 (series below 1e-4: the next term x^6/7 < 1e-24).
double gamma_factor(double x) {
    if (x < 1e-4) return 1.0 - x * x / 3.0 + x * x * x * x / 5.0;
    return std::atan(x) / x;
}

void fill_terms(const std::vector<SrssTerm>& terms, const PreparedLoad& load, PeakEstimate& e,
                double& srss) {
    const Eigen::Index nt = static_cast<Eigen::Index>(terms.size());
    e.coefficients.resize(nt);
    e.omegas.resize(nt);
    e.damping_ratios.resize(nt);
    e.SD.resize(nt);
    double sum = 0.0;
    for (Eigen::Index j = 0; j < nt; ++j) {
        const SrssTerm& t = terms[j];
        e.coefficients[j] = t.coefficient;
        e.omegas[j] = t.omega;
        e.damping_ratios[j] = t.damping_ratio;
        e.SD[j] = load.peaks(t.omega, t.damping_ratio, false).displacement;
        const double c = t.coefficient * e.SD[j];
        sum += c * c;
    }
    srss = std::sqrt(sum);
}

}  // namespace

std::vector<PeakEstimate> peak_estimate(const System& system, const ImpactLoad& load,
                                        const std::vector<TunedPair>& pairs,
                                        const std::string& spectrum) {
    const auto& names = peak_spectra();
    bool known = false;
    std::string listed;
    for (const auto& s : names) {
        known = known || s == spectrum;
        listed += (listed.empty() ? "'" : ", '") + s + "'";
    }
    if (!known) fail("spectrum", "one of " + listed, "'" + spectrum + "'");
    const GreenModel g = green_model(system, load.x(), pairs);
    const bool residual = spectrum.rfind("residual", 0) == 0;
    const bool pseudo = spectrum.size() >= 3 && spectrum.compare(spectrum.size() - 3, 3, "psv") == 0;
    const PreparedLoad prepared(load);
    std::vector<PeakEstimate> out;
    for (int r = 0; r < system.n_equipment(); ++r) {
        PeakEstimate e;
        e.item = r;
        double srss = 0.0;
        fill_terms(g.srss[r], prepared, e, srss);
        const int k = g.pair_of_item[r];
        if (k < 0) {
            e.formula = "srss";
            e.estimate = srss;
        } else {
            const TunedPairModel& t = g.tuned[k];
            const double th = t.theta, xm = t.xi, Om = t.pair.Omega;
            const double Gam = xm > 0.0 ? gamma_factor(th / xm) : 0.0;  // xi = 0: Gamma -> 0
            const OscillatorPeaks pk = prepared.peaks(Om, 0.5 * xm, !pseudo);
            const double sd = residual ? pk.residual_displacement : pk.displacement;
            const double sv = residual ? pk.residual_velocity : pk.velocity;
            const double S = pseudo ? Om * sd : sv;
            // theta^2 + xi^2 > 0: theta = 0 needs alpha xi = 0 and xi^2 >= gamma > 0
            const double dom = t.amplitude * std::exp(-Gam) * S / (Om * std::sqrt(th * th + xm * xm));
            e.formula = "tuned";
            e.mode = t.pair.mode;
            e.Omega = Om;
            e.alpha = t.pair.alpha;
            e.gamma = t.pair.gamma;
            e.theta = th;
            e.rho = t.rho;
            e.xi = xm;
            e.Gamma = Gam;
            e.spectrum = spectrum;
            e.spectrum_value = S;
            e.dominant = dom;
            e.non_dominant = srss;
            e.estimate = std::hypot(dom, srss);
        }
        out.push_back(std::move(e));
    }
    return out;
}

Eigen::VectorXd spectrum_peak(const System& system, const ImpactLoad& load,
                              const std::vector<TunedPair>& pairs, const std::string& spectrum) {
    const std::vector<PeakEstimate> est = peak_estimate(system, load, pairs, spectrum);
    Eigen::VectorXd out(static_cast<Eigen::Index>(est.size()));
    for (std::size_t r = 0; r < est.size(); ++r) out[static_cast<Eigen::Index>(r)] = est[r].estimate;
    return out;
}

double spectrum_peak_of_item(const System& system, const ImpactLoad& load, int item,
                             double tuning_threshold, const std::string& spectrum,
                             std::string& formula) {
    if (item < 0 || item >= system.n_equipment()) {
        fail("item", "in [0, " + std::to_string(system.n_equipment()) + ")",
             static_cast<double>(item));
    }
    const std::vector<PeakEstimate> est =
        peak_estimate(system, load, tuned_pairs(system, tuning_threshold), spectrum);
    formula = est[static_cast<std::size_t>(item)].formula;
    return est[static_cast<std::size_t>(item)].estimate;
}

}  // namespace beamequip
