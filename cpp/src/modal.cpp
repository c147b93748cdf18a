#include "beamequip/modal.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/validate.hpp"
#include "modal_detail.hpp"

namespace beamequip {

namespace {
constexpr double kTwoPi = 2.0 * kPi;

// Why the eigenvalue spread is too large, in the user's terms: the highest frequency is an
// item's (far stiffer than the structure) or the last retained mode's (too many modes), and
// the units look inconsistent when the structure's fundamental period is beyond any
// structure's (over 100 s, or under 10 microseconds).
std::string spread_cause(const System& system) {
    const Structure& st = system.structure();
    const auto* beam = dynamic_cast<const Beam*>(&st);
    const std::string noun = beam ? "beam" : "structure";
    const double W1 = st.frequency(1), Wn = system.beam_frequencies()[system.n_modes() - 1];
    double w_item = 0.0;
    int r_item = -1;
    for (int r = 0; r < system.n_equipment(); ++r) {
        const double w = system.equipment()[r].frequency();
        if (w > w_item) {
            w_item = w;
            r_item = r;
        }
    }
    std::string cause;
    const bool item_on_top = r_item >= 0 && w_item >= Wn;
    if (item_on_top) {
        cause = item_name(r_item) + " has the fixed-base frequency " + format_value(w_item) +
                " rad/s, " + format_value(w_item / W1) + " times the " + noun + "'s fundamental " +
                format_value(W1) + " rad/s";
    } else {
        // Omega_n / Omega_1 = n^2 on the simply supported beam
        const bool n_squared = beam && beam->supports() == Supports::PinnedPinned;
        cause = "the " + std::to_string(system.n_modes()) + (beam ? " beam" : "") +
                " modes retained span Omega_n/Omega_1 = " + (n_squared ? "n^2 = " : "") +
                format_value(Wn / W1);
    }
    const double period = kTwoPi / W1;
    if (period > 100.0 || period < 1e-5) {
        cause += "; the units look inconsistent: the " + noun + "'s fundamental period is " +
                 format_value(period) + " s (" + st.units_hint() + ")";
    } else if (item_on_top) {
        cause += ": an item that much stiffer than the " + noun +
                 " is better modelled as a rigid mass on it";
    } else {
        cause += ": retain fewer " + std::string(beam ? "beam " : "") + "modes";
    }
    return cause;
}

// λ_j = ψᵀK̄ψ / ψᵀM̄ψ of each mode, with K̄ = diag(0, Ω²) + Σ_r k_r w_r w_rᵀ of Eq. 1.6 summed
// term by term (docs/derivation.md Part I §2): every term is ≥ 0, so the sum keeps its
// digits, where the solver's eigenvalues hold only about eps λ_max. An item's stretch
// u_r − y(x_r) is a difference, but its rounding moves k_r × stretch² by at most about
// 2 eps m_r λ u_r², within 2 eps of the quotient. The quotient of a computed shape is then
// off by Σ_k (eps λ_max)² / |λ_k − λ_j| (its error in the other modes, squared).
Eigen::VectorXd rayleigh_quotients(const System& system, const Eigen::MatrixXd& shapes) {
    const int m = system.n_equipment(), n = system.n_modes();
    const Eigen::VectorXd& Om = system.beam_frequencies();
    const Eigen::VectorXd& mass = system.mass_diagonal();
    const Eigen::MatrixXd& phi = system.mode_shapes_at_items();
    Eigen::VectorXd out(shapes.cols());
    for (Eigen::Index j = 0; j < shapes.cols(); ++j) {
        const double* psi = shapes.col(j).data();
        double stiffness = 0.0, inertia = 0.0;
        for (int i = 0; i < n; ++i) {
            const double U = psi[m + i];
            stiffness += Om[i] * Om[i] * U * U;
            inertia += U * U;
        }
        for (int r = 0; r < m; ++r) {
            double y = 0.0;  // the structure's displacement under item r
            for (int i = 0; i < n; ++i) y += phi(r, i) * psi[m + i];
            const double stretch = psi[r] - y;
            stiffness +=
                system.equipment()[static_cast<std::size_t>(r)].stiffness() * stretch * stretch;
            inertia += mass[r] * psi[r] * psi[r];
        }
        out[j] = stiffness / inertia;
    }
    return out;
}
}  // namespace

Eigen::VectorXd ModalResult::periods() const {
    return frequencies.unaryExpr([](double w) { return kTwoPi / w; });
}

void normalize_signs(const Eigen::VectorXd& mass_diagonal, Eigen::MatrixXd& shapes) {
    const Eigen::VectorXd sqrt_m = mass_diagonal.cwiseSqrt();
    const Eigen::Index N = shapes.rows();
    for (Eigen::Index j = 0; j < shapes.cols(); ++j) {
        // the first entry of |M^{1/2} psi| within 1e-12 of its largest sets the sign (no
        // temporary per column: this runs once per mode of every pole model)
        const double* psi = shapes.col(j).data();
        double vmax = 0.0;
        for (Eigen::Index k = 0; k < N; ++k) vmax = std::max(vmax, std::abs(sqrt_m[k] * psi[k]));
        Eigen::Index k = 0;
        while (std::abs(sqrt_m[k] * psi[k]) < vmax * (1.0 - 1e-12)) ++k;
        if (sqrt_m[k] * psi[k] < 0.0) shapes.col(j) *= -1.0;
    }
}

ModalResult exact_modes(const System& system) {
    // The solver fixes every eigenvalue to about eps * lambda_max and every shape to
    // eps * lambda_max / gap: beyond a spread of 1e12 the lowest modes keep fewer than four
    // correct digits, a plausible wrong answer (the Rayleigh quotients below would keep the
    // frequencies better, but not the shapes). Refuse it.
    auto refuse = [&](double spread, const std::string& shown) {
        throw InvalidArgument("K",
                              "such that lambda_max/lambda_min of M^-1/2 K M^-1/2 is <= " +
                                  format_value(kMaxEigenvalueSpread) +
                                  " (beyond it the lowest modes lose their digits; " +
                                  spread_cause(system) + ")",
                              shown, spread);
    };
    // Before the O(N³) solve: lambda_max >= max_k A_kk and lambda_min <= min_k A_kk (the
    // Rayleigh quotients of unit vectors), so a diagonal that spans more than the limit proves
    // the spread beyond it (5000 beam modes took minutes to be refused after the solve)
    const Eigen::VectorXd diag = system.K().diagonal().cwiseQuotient(system.mass_diagonal());
    const double diag_spread = diag.maxCoeff() / diag.minCoeff();
    if (diag_spread > kMaxEigenvalueSpread) {
        refuse(diag_spread, "at least " + format_beyond(diag_spread, kMaxEigenvalueSpread));
    }
    const Eigen::VectorXd inv_sqrt_m = system.mass_diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd A =
        inv_sqrt_m.asDiagonal() * system.K() * inv_sqrt_m.asDiagonal();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(A);
    if (solver.info() != Eigen::Success) {
        throw std::runtime_error("exact_modes: the symmetric eigen-solver did not converge");
    }
    ModalResult out;
    out.method = "exact";
    const Eigen::VectorXd& lambda = solver.eigenvalues();
    if (!(lambda.minCoeff() > 0.0)) {
        throw std::runtime_error("exact_modes: K is not positive definite (smallest eigenvalue " +
                                 format_value(lambda.minCoeff()) + ")");
    }
    const double spread = lambda.maxCoeff() / lambda.minCoeff();
    if (spread > kMaxEigenvalueSpread) refuse(spread, format_beyond(spread, kMaxEigenvalueSpread));
    out.shapes = inv_sqrt_m.asDiagonal() * solver.eigenvectors();
    normalize_signs(system.mass_diagonal(), out.shapes);
    // The eigenvalues by the shapes' Rayleigh quotients: the solver's were 5.6e-10 to 1.4e-8
    // off on the systems of test_exact_frequencies_to_round_off_against_40_digits, these are
    // within 1e-13. A quotient that is not positive (no valid input gives one) keeps the
    // solver's value; two that round-off reorders are put back in order, with their shapes.
    Eigen::VectorXd polished = rayleigh_quotients(system, out.shapes);
    for (Eigen::Index j = 0; j < polished.size(); ++j) {
        if (!(polished[j] > 0.0) || !std::isfinite(polished[j])) polished[j] = lambda[j];
    }
    if (!std::is_sorted(polished.data(), polished.data() + polished.size())) {
        std::vector<Eigen::Index> order(static_cast<std::size_t>(polished.size()));
        for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<Eigen::Index>(k);
        std::stable_sort(order.begin(), order.end(),
                         [&](Eigen::Index a, Eigen::Index b) { return polished[a] < polished[b]; });
        const Eigen::VectorXd values = polished;
        const Eigen::MatrixXd columns = out.shapes;
        for (std::size_t k = 0; k < order.size(); ++k) {
            polished[static_cast<Eigen::Index>(k)] = values[order[k]];
            out.shapes.col(static_cast<Eigen::Index>(k)) = columns.col(order[k]);
        }
    }
    out.frequencies = polished.cwiseSqrt();
    return out;
}

double default_t_end(const System& system, const ImpactLoad& load) {
    return beat_window(exact_modes(system).frequencies, load.duration());
}

double beat_window(const Eigen::VectorXd& frequencies, double duration) {
    Eigen::VectorXd w = frequencies;
    return detail::beat_window_in_place(w, duration);
}

namespace {
// beat_window's rule: at least kBeatPeriods lowest periods, at most kBeatCapPeriods.
constexpr double kBeatPeriods = 10.0;
constexpr double kBeatCapPeriods = 1000.0;
}  // namespace

double detail::beat_window_rule(double w1, double min_gap, double duration) {
    const double t1 = kTwoPi / w1;
    const double beat = min_gap > 0.0 ? kTwoPi / min_gap : 0.0;
    return duration + std::min(std::max(kBeatPeriods * t1, beat), kBeatCapPeriods * t1);
}

double detail::beat_cap_gap(double w1) {
    return w1 / kBeatCapPeriods;
}

double detail::beat_window_in_place(Eigen::VectorXd& w, double duration) {
    std::sort(w.data(), w.data() + w.size());
    double min_gap = HUGE_VAL;
    for (Eigen::Index j = 1; j < w.size(); ++j) {
        const double gap = w[j] - w[j - 1];
        if (gap > 0.0) min_gap = std::min(min_gap, gap);
    }
    return beat_window_rule(w[0], min_gap, duration);
}

}  // namespace beamequip
