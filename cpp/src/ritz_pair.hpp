#pragma once
// Internal (not installed): the damped two-mode Rayleigh–Ritz block of the first-order pole
// model (a tuned pair) in closed form, without the 4×4 eigen-solver. docs/derivation.md
// (Part IV) §2.
#include <Eigen/Core>
#include <complex>

namespace beamequip::detail {

/// The two poles (Im s > 0) of M ÿ + C ẏ + K y = b p for a 2-mode block, each with a null
/// vector y of P(s) = s² M + s C + K and its load factor β = yᵀb / (yᵀ P'(s) y): the residue
/// of the block's transfer function P(s)⁻¹ b at s is y β.
struct PairPoles {
    std::complex<double> s[2];
    Eigen::Vector2cd y[2];
    std::complex<double> beta[2];
};

/// The roots of the quartic det P(s) by Newton's method from the undamped pair (the closed-form
/// 2×2 generalized eigenvalues) with the block's own modal damping, the second root with the
/// first (and its conjugate) divided out. M symmetric positive definite, C and K symmetric.
/// Returns false (out unspecified) where that does not apply cleanly: a real or nearly double
/// root (relative separation below 1e-6), an undamped frequency not positive, or no
/// convergence; the caller's eigen-solver then decides.
bool pair_poles(const Eigen::Matrix2d& M, const Eigen::Matrix2d& C, const Eigen::Matrix2d& K,
                const Eigen::Vector2d& b, PairPoles& out);

}  // namespace beamequip::detail
