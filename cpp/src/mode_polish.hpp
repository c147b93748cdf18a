#pragma once
/// \file mode_polish.hpp
/// (internal) The structured polish of a complex mode of Eq. 1.6 found by a dense eigen-solve
/// (docs/derivation.md (Part I) §4, "Weakly coupled items").
///
/// A dense eigen-solver fixes every entry of an eigenvector to about eps ‖A‖ / gap in absolute
/// terms. An item the beam barely moves (a few 1e-6 L from a clamped end, where φ_i(x) grows
/// as (β_i x)²) has entries far below that in the modes it does not dominate, and its exact
/// displacement came out wrong by factors. Eq. 1.6 is diagonal plus rank m: for a mode y
/// (the unknowns Y = (u, U), items first) at the pole s, with g_r = c_r s + k_r and
/// w_r = Σ_i φ_i(x_r) U_i the beam's displacement under item r,
///
///     item r:      (m_r s² + g_r) u_r = g_r w_r,
///     beam mode i: (s² + 2 ζ_i Ω_i s + Ω_i²) U_i = −s² Σ_r φ_i(x_r) m_r u_r,
///
/// so every entry off its own resonance (its denominator at least kPolishSeparation of the
/// sum of its terms' magnitudes) follows from the others as a product of small factors, to
/// full relative accuracy. The polish solves these rows for those entries: the beam modes'
/// rows substituted into the items', a linear system in the solved items (one unknown for a
/// single item's beam mode, none for an item's own mode), then the beam modes from the items;
/// the entries nearer resonance, and always the nearest (the mode's carrier), are kept. It
/// keeps the dense vector where the solution is not finite or would move an entry by more
/// than the dense solution can be off.

#include <Eigen/Core>
#include <Eigen/LU>
#include <complex>
#include <vector>

#include "beamequip/constants.hpp"
#include "beamequip/system.hpp"

namespace beamequip::detail {

class ModePolish {
  public:
    explicit ModePolish(const System& system);

    /// The mode y of the pole s polished in place, and its load factor y_jᵀ P / a_j
    /// (a_j = normalization(s, y)): with y, u = Σ_j y_j (load factor) ∫ e^{s_j (t − τ)} p, the
    /// form both of the exact propagator's set-ups and the exact pole model give their modes.
    /// A nearly defective mode (condition below kModalConditionFloor: near an exceptional
    /// point a_j vanishes and the pair's residues, which cancel, lose their digits in it)
    /// keeps the dense y, its pole and `dense_factor`, the eigen-solution's own load factor.
    /// Otherwise the pole s is refined with the mode (one Newton step on yᵀQ(s)y = 0, taken
    /// where the polish holds and the step is at most kPolishAcceptance of |s|), in place.
    std::complex<double> polished_mode(std::complex<double>& s, Eigen::Ref<Eigen::VectorXcd> y,
                                       const Eigen::VectorXcd& P,
                                       std::complex<double> dense_factor);

  private:
    /// Polish the mode y (N entries, Eq. 1.6 unknowns) of the pole s in place, y equal to
    /// m_dense on entry; false (y unchanged) where the solved entries are not finite or would
    /// change y beyond kPolishAcceptance of its largest entry (constants.hpp).
    bool polish(std::complex<double> s, Eigen::Ref<Eigen::VectorXcd> y);

    /// m_w = the beam's displacement under each item, w_r = Σ_i φ_i(x_r) y_{m+i} (O(n m)),
    /// which normalization() and rayleigh() read: call it first for the y they are given.
    void beam_under_items(const Eigen::Ref<const Eigen::VectorXcd>& y);

    /// yᵀ (2 s M̄ + C̄) y, from the structure of Eq. 1.6 (O(N m), with m_w of this y): the
    /// modal superposition of the quadratic eigenproblem is
    /// u = Σ_j y_j y_jᵀ P / (that) · ∫ e^{s_j (t − τ)} p.
    std::complex<double> normalization(std::complex<double> s,
                                       const Eigen::Ref<const Eigen::VectorXcd>& y) const;

    /// yᵀ Q(s) y, Q(s) = s² M̄ + s C̄ + K̄, from the rows of Eq. 1.6 (O(N m), with m_w of this
    /// y): 0 at a pole with its mode, and its derivative in s is normalization(s, y).
    std::complex<double> rayleigh(std::complex<double> s,
                                  const Eigen::Ref<const Eigen::VectorXcd>& y);

    /// |a| / (2 |s| Σ_k M̄_kk |y_k|²) with a = normalization(s, y): 1 for an undamped mode, 0
    /// at an exceptional point.
    double condition(std::complex<double> s, const Eigen::Ref<const Eigen::VectorXcd>& y,
                     std::complex<double> a) const;

    int m_m = 0, m_n = 0;
    Eigen::VectorXd m_mass, m_k, m_c;         // items: m_r, k_r, c_r
    Eigen::VectorXd m_Omega, m_zeta;          // beam modes: Ω_i, ζ_i (unit modal masses)
    Eigen::MatrixXd m_phi;                    // (m, n) φ_i(x_r)
    // buffers: m_dense the mode as given; m_w the beam under the items (beam_under_items);
    // m_g the items' c_r s + k_r, m_d every row's
    // denominator, m_inv_d 1 / D_i of the solved beam modes (0 for the kept); m_H the solved
    // items' rows of s² H_rq m_q, m_A and m_rhs their system, m_index which items they are
    Eigen::VectorXcd m_dense, m_w, m_F, m_g, m_d, m_inv_d, m_rhs;
    Eigen::MatrixXcd m_H, m_A;
    Eigen::PartialPivLU<Eigen::MatrixXcd> m_lu;
    std::vector<int> m_index;
    Eigen::Array<bool, Eigen::Dynamic, 1> m_solve;
};

}  // namespace beamequip::detail
