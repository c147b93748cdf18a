#include "beamequip/peak.hpp"

#include <cmath>
#include <limits>
#include <optional>

#include "beamequip/spectrum.hpp"
#include "beamequip/validate.hpp"
#include "green_detail.hpp"
#include "per_thread.hpp"

namespace beamequip {

namespace {

// arctan(x)/x, with its limit 1 at x = 0 (series below 1e-4: the next term x^6/7 < 1e-24).
double gamma_factor(double x) {
    if (x < 1e-4) return 1.0 - x * x / 3.0 + x * x * x * x / 5.0;
    return std::atan(x) / x;
}

// The spectrum choice of the tuned estimate: its name checked against peak_spectra() (the
// message lists the names only on failure).
void parse_spectrum(const std::string& spectrum, bool& residual, bool& pseudo) {
    const auto& names = peak_spectra();
    bool known = false;
    for (const auto& s : names) known = known || s == spectrum;
    if (!known) {
        std::string listed;
        for (const auto& s : names) listed += (listed.empty() ? "'" : ", '") + s + "'";
        fail("spectrum", "one of " + listed, "'" + spectrum + "'");
    }
    residual = spectrum.rfind("residual", 0) == 0;
    pseudo = spectrum.size() >= 3 && spectrum.compare(spectrum.size() - 3, 3, "psv") == 0;
}

// An oscillator PreparedLoad::peaks accepts (it throws for any other).
bool valid_oscillator(double w, double xi) {
    return std::isfinite(w) && w > 0.0 && std::isfinite(xi) && xi >= 0.0 && xi < 1.0;
}

// The SRSS of the terms, sqrt(sum_j (c_j S_D(omega_j, xi_j))^2); with e the terms and their
// S_D are also stored. Without e a term with c_j = 0 adds exactly 0 and its S_D is not
// computed (unless its oscillator is invalid: then peaks() raises its error as before).
double srss_of(const std::vector<SrssTerm>& terms, const PreparedLoad& load, PeakEstimate* e) {
    const Eigen::Index nt = static_cast<Eigen::Index>(terms.size());
    if (e) {
        e->coefficients.resize(nt);
        e->omegas.resize(nt);
        e->damping_ratios.resize(nt);
        e->SD.resize(nt);
    }
    // sqrt(sum c^2) with a running scale (as a BLAS nrm2 does): no overflow for huge loads
    double scale = 0.0, ssq = 1.0;
    for (Eigen::Index j = 0; j < nt; ++j) {
        const SrssTerm& t = terms[j];
        if (!e && t.coefficient == 0.0 && valid_oscillator(t.omega, t.damping_ratio)) continue;
        const double SD = load.peaks(t.omega, t.damping_ratio, false).displacement;
        if (e) {
            e->coefficients[j] = t.coefficient;
            e->omegas[j] = t.omega;
            e->damping_ratios[j] = t.damping_ratio;
            e->SD[j] = SD;
        }
        const double c = std::abs(t.coefficient * SD);
        if (c == 0.0) continue;
        if (c > scale) {
            ssq = 1.0 + ssq * (scale / c) * (scale / c);
            scale = c;
        } else {
            ssq += (c / scale) * (c / scale);
        }
    }
    return scale * std::sqrt(ssq);
}

// The buffers of estimate_all: the §4 model and the prepared load (of the last call's load).
struct EstimateBuffers {
    GreenModel model;
    std::optional<PreparedLoad> prepared;
};

// The estimates of every item into est (m); with details, the full PeakEstimate of each.
void estimate_all(const System& system, const ImpactLoad& load, double tuning_threshold,
                  const std::string& spectrum, std::vector<PeakEstimate>* details, double* est) {
    bool residual = false, pseudo = false;
    parse_spectrum(spectrum, residual, pseudo);
    // kept per thread, so that a repeated estimate of a system of one size allocates nothing
    // (but its result) for the paper's model
    EstimateBuffers& kept = detail::per_thread<EstimateBuffers>();
    GreenModel& g = kept.model;
    detail::closed_form_model(system, load.x(), tuning_threshold, false, g);
    if (kept.prepared) {
        kept.prepared->assign(load);
    } else {
        kept.prepared.emplace(load);  // the first load of the thread
    }
    const PreparedLoad& prepared = *kept.prepared;
    const int m = system.n_equipment();
    if (details) details->reserve(static_cast<std::size_t>(m));
    for (int r = 0; r < m; ++r) {
        PeakEstimate* e = nullptr;
        if (details) {
            details->emplace_back();
            e = &details->back();
            e->item = r;
        }
        const double srss = srss_of(g.srss[r], prepared, e);
        const int k = g.pair_of_item[r];
        double estimate = 0.0;
        if (k < 0) {
            estimate = srss;
            if (e) e->formula = g.paper ? "srss" : "modal_srss";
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
            estimate = std::hypot(dom, srss);
            if (e) {
                e->formula = "tuned";
                e->mode = t.pair.mode;
                e->Omega = Om;
                e->alpha = t.pair.alpha;
                e->gamma = t.pair.gamma;
                e->theta = th;
                e->rho = t.rho;
                e->xi = xm;
                e->Gamma = Gam;
                e->spectrum = spectrum;
                e->spectrum_value = S;
                e->dominant = dom;
                e->non_dominant = srss;
            }
        }
        if (e) e->estimate = estimate;
        est[r] = estimate;
    }
}

}  // namespace

std::vector<PeakEstimate> peak_estimate(const System& system, const ImpactLoad& load,
                                        double tuning_threshold, const std::string& spectrum) {
    std::vector<PeakEstimate> out;
    Eigen::VectorXd est(system.n_equipment());
    estimate_all(system, load, tuning_threshold, spectrum, &out, est.data());
    return out;
}

Eigen::VectorXd spectrum_peak(const System& system, const ImpactLoad& load,
                              double tuning_threshold, const std::string& spectrum) {
    Eigen::VectorXd out(system.n_equipment());
    estimate_all(system, load, tuning_threshold, spectrum, nullptr, out.data());
    return out;
}

}  // namespace beamequip
