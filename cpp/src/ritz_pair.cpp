// The tuned pair's Ritz block in closed form (ritz_pair.hpp).
#include "ritz_pair.hpp"

#include <cmath>

#include "characteristic.hpp"  // inv, mul

namespace beamequip::detail {

using cd = std::complex<double>;

namespace {

// A null vector of the singular symmetric 2×2 [p00 p01; p01 p11]: from the row of the larger
// diagonal entry, (−p01, p00) or (p11, −p01).
template <class T>
Eigen::Matrix<T, 2, 1> null_vector(T p00, T p01, T p11) {
    if (std::norm(p11) > std::norm(p00)) return {p11, -p01};  // |·|² (no hypot call)
    return {-p01, p00};
}

}  // namespace

bool pair_poles(const Eigen::Matrix2d& M, const Eigen::Matrix2d& C, const Eigen::Matrix2d& K,
                const Eigen::Vector2d& b, PairPoles& out) {
    // det P(s) = a4 s⁴ + a3 s³ + a2 s² + a1 s + a0
    const double a4 = M(0, 0) * M(1, 1) - M(0, 1) * M(0, 1);
    const double a3 = M(0, 0) * C(1, 1) + C(0, 0) * M(1, 1) - 2.0 * M(0, 1) * C(0, 1);
    const double a2 = M(0, 0) * K(1, 1) + C(0, 0) * C(1, 1) + K(0, 0) * M(1, 1) -
                      C(0, 1) * C(0, 1) - 2.0 * M(0, 1) * K(0, 1);
    const double a1 = C(0, 0) * K(1, 1) + K(0, 0) * C(1, 1) - 2.0 * C(0, 1) * K(0, 1);
    const double a0 = K(0, 0) * K(1, 1) - K(0, 1) * K(0, 1);
    // undamped: a4 λ² − bl λ + a0 = 0, λ = ω²
    const double bl = M(0, 0) * K(1, 1) + K(0, 0) * M(1, 1) - 2.0 * M(0, 1) * K(0, 1);
    const double disc = bl * bl - 4.0 * a4 * a0;
    // two positive undamped eigenvalues λ (sum bl / a4, product a0 / a4), distinct
    if (!(a4 > 0.0) || !(a0 > 0.0) || !(bl > 0.0) || !(disc > 0.0)) return false;
    const double q = 0.5 * (bl + std::sqrt(disc));  // the larger a4 λ: no cancellation
    const double lam[2] = {a0 / q, q / a4};
    cd roots[2];
    for (int k = 0; k < 2; ++k) {
        // the undamped mode y, the null vector of K − λM, and its damping
        const Eigen::Vector2d y = null_vector(K(0, 0) - lam[k] * M(0, 0), K(0, 1) - lam[k] * M(0, 1),
                                              K(1, 1) - lam[k] * M(1, 1));
        const double my = y.dot(M * y), cy = y.dot(C * y);
        if (!(my > 0.0) || !(lam[k] > 0.0)) return false;
        const double w = std::sqrt(lam[k]);
        cd s(-0.5 * cy / my, w);
        bool converged = false;
        for (int it = 0; it < 40 && !converged; ++it) {
            const cd p = (((a4 * s + a3) * s + a2) * s + a1) * s + a0;
            const cd dp = ((4.0 * a4 * s + 3.0 * a3) * s + 2.0 * a2) * s + a1;
            cd g = mul(dp, inv(p));  // (log det)'
            if (k == 1) g -= inv(s - roots[0]) + inv(s - std::conj(roots[0]));
            if (!std::isfinite(g.real()) || !std::isfinite(g.imag())) {
                converged = p == 0.0;  // exactly on the root
                break;
            }
            const cd delta = -inv(g);
            s += delta;
            converged = std::norm(delta) <= 1e-28 * std::norm(s);
        }
        if (!converged || !(s.imag() > 1e-6 * std::sqrt(std::norm(s)))) return false;
        roots[k] = s;
    }
    if (std::norm(roots[0] - roots[1]) <= 1e-12 * std::norm(roots[0])) return false;
    for (int k = 0; k < 2; ++k) {
        const cd s = roots[k];
        const Eigen::Vector2cd y = null_vector((M(0, 0) * s + C(0, 0)) * s + K(0, 0),
                                               (M(0, 1) * s + C(0, 1)) * s + K(0, 1),
                                               (M(1, 1) * s + C(1, 1)) * s + K(1, 1));
        const Eigen::Matrix2cd dP = 2.0 * s * M.cast<cd>() + C.cast<cd>();
        const cd den = (y.transpose() * dP * y).value();
        if (!(std::norm(den) > 0.0)) return false;
        out.s[k] = s;
        out.y[k] = y;
        out.beta[k] = (y.transpose() * b.cast<cd>()).value() / den;
    }
    return true;
}

}  // namespace beamequip::detail
