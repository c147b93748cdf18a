#include "beamequip/modal.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "beamequip/validate.hpp"

namespace beamequip {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}

Eigen::VectorXd ModalResult::periods() const {
    return frequencies.unaryExpr([](double w) { return kTwoPi / w; });
}

void normalize_signs(const Eigen::VectorXd& mass_diagonal, Eigen::MatrixXd& shapes) {
    const Eigen::VectorXd sqrt_m = mass_diagonal.cwiseSqrt();
    for (Eigen::Index j = 0; j < shapes.cols(); ++j) {
        const Eigen::VectorXd v = sqrt_m.cwiseProduct(shapes.col(j)).cwiseAbs();
        const double vmax = v.maxCoeff();
        Eigen::Index k = 0;
        while (v[k] < vmax * (1.0 - 1e-12)) ++k;
        if (sqrt_m[k] * shapes(k, j) < 0.0) shapes.col(j) *= -1.0;
    }
}

ModalResult exact_modes(const System& system) {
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
    // The solver fixes every eigenvalue to about eps * lambda_max: beyond a spread of 1e12 the
    // lowest ones keep fewer than four correct digits, a plausible wrong answer. Refuse it.
    const double spread = lambda.maxCoeff() / lambda.minCoeff();
    if (spread > kMaxEigenvalueSpread) {
        fail("K", "such that lambda_max/lambda_min of M^-1/2 K M^-1/2 is <= 1e12 (the lowest "
                  "frequencies would lose their digits; an item much stiffer than the beam is "
                  "better modelled as a mass on it)",
             spread);
    }
    out.frequencies = lambda.cwiseSqrt();
    out.shapes = inv_sqrt_m.asDiagonal() * solver.eigenvectors();
    normalize_signs(system.mass_diagonal(), out.shapes);
    return out;
}

double default_t_end(const System& system, const ImpactLoad& load) {
    return beat_window(exact_modes(system).frequencies, load.duration());
}

double beat_window(const Eigen::VectorXd& frequencies, double duration) {
    Eigen::VectorXd w = frequencies;
    std::sort(w.data(), w.data() + w.size());
    const double t1 = kTwoPi / w[0];
    double window = 10.0 * t1;
    for (Eigen::Index j = 1; j < w.size(); ++j) {
        const double gap = w[j] - w[j - 1];
        if (gap > 0.0) window = std::max(window, kTwoPi / gap);
    }
    return duration + std::min(window, 1000.0 * t1);
}

}  // namespace beamequip
