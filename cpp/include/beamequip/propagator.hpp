#pragma once
/// \file propagator.hpp
/// Exact solution of Eq. 1.6 for piecewise-linear loads: state-space propagation.
///
/// The first-order form z = (u, u'), z' = A z + B p(t) with A = [0 I; -M^-1 K  -M^-1 C] and
/// B = (0, M^-1 P). The equipment damping is non-classical, so real modes do not decouple the
/// system; A is diagonalized once with complex modes, A = V diag(lambda) V^-1 (with an undamped
/// beam C̄ has rank m and the modes are found in O(N^2 m^2) from the undamped ones; otherwise
/// by a dense O((2N)^3) eigen-solve), and every modal
/// coordinate q_j' = lambda_j q_j + b_j p(t) is advanced by its exact recurrence over each
/// linear piece of p (O(N) per step). If V is too ill-conditioned (a nearly defective A) the
/// dense matrix exponential of the augmented system is used instead (O(N^2) per step).

#include <Eigen/Core>
#include <complex>
#include <string>

#include "beamequip/history.hpp"
#include "beamequip/load.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// How the exact propagator advances the state.
enum class PropagatorKind {
    automatic,  ///< complex modal unless V is ill-conditioned (rcond < 1e-4), then dense
    modal,      ///< complex modal recurrence, O(N) per step
    dense,      ///< augmented matrix exponential, O(N^2) per step
    /// complex modal from the general O((2N)^3) eigen-solve of the state matrix always
    /// (automatic and modal solve the structured O(N^2 m^2) problem instead when the beam is
    /// undamped, so that C̄ has rank m, and fall back to the general one where its checks
    /// fail); for tests and comparisons
    modal_general
};

/// Exact propagation from rest; the state can be advanced to any later time.
class ExactPropagator {
public:
    ExactPropagator(const System& system, const ImpactLoad& load,
                    PropagatorKind kind = PropagatorKind::automatic);

    /// Advance the state from time() to t1 >= time(), exactly (the interval is split at the
    /// load's knots). Allocation-free when t1 - time() equals the previous step length.
    void advance_to(double t1);
    double time() const { return m_t; }
    /// Displacements u (N) at time() [length].
    const Eigen::VectorXd& displacement();
    /// Velocities u' (N) at time().
    const Eigen::VectorXd& velocity();
    /// Displacements of the m items only, cheaper than displacement() in modal form.
    const Eigen::VectorXd& equipment_displacement();
    /// The kind actually used ("modal" or "dense").
    std::string kind() const { return m_modal ? "modal" : "dense"; }
    /// Reciprocal condition estimate of the complex modal matrix V (1 = perfect; for the
    /// structured set-up min_j |eta_j^T (2 lambda_j + C) eta_j| / (2 |lambda_j| |eta_j|^2)).
    double modal_rcond() const { return m_rcond; }
    /// How the complex modes were found: "structured" (O(N^2 m^2), undamped beam), "general"
    /// (dense eigen-solve of the state matrix) or "" in dense form.
    const std::string& modal_setup() const { return m_setup; }

    /// Modes still propagated (all 2N state modes count their conjugate once; 0 in dense form).
    int active_modes() const { return m_modal ? m_active : 0; }

    /// Stop propagating modes whose whole future contribution to the item displacements is
    /// negligible: once the load has ended (time() >= the last knot) every modal coordinate
    /// evolves as q_j e^{lambda_j t} with |e^{lambda_j t}| <= 1, so dropping mode j changes
    /// u_r by at most |V_rj q_j| for all later times. Modes are dropped (in index order)
    /// while the sum of the dropped bounds of every item r stays within
    /// tolerance * item_scale[r]; the sums accumulate over calls, so the item displacements
    /// computed afterwards stay within tolerance * item_scale[r] of the exact ones (item_scale
    /// non-decreasing between calls, e.g. the running peaks). A no-op before the load ends or
    /// in dense form. Allocation-free. Returns the number of modes dropped by this call.
    int drop_negligible_modes(const Eigen::VectorXd& item_scale, double tolerance);
    /// The accumulated bound of drop_negligible_modes on |u_r - u_r(all modes)|, per item.
    const Eigen::VectorXd& dropped_bound() const { return m_dropped; }

private:
    struct StepCache {
        double h = -1.0;
        // modal: e^{lambda h} and the load gains b psi0, b psi1 (psi0 = (e-1)/lambda,
        // psi1 = (e-1-lambda h)/(lambda^2 h)), real and imaginary parts apart
        Eigen::VectorXd er, ei, g0r, g0i, g1r, g1i;
        Eigen::MatrixXd Phi;             // dense: e^{A h}
        Eigen::VectorXd Ga, Gb;          // dense: load gains for p0 and the slope
    };
    void prepare(double h, StepCache& c) const;
    void advance_piece(double h, double p0, double p1, bool whole_step);
    void swap_modes(int i, int j);

    const System& m_system;
    const ImpactLoad& m_load;
    bool m_modal = true;
    double m_rcond = 1.0;
    std::string m_setup;
    double m_t = 0.0;
    int m_m = 0, m_N = 0;
    // modal form: only one eigenvalue of each conjugate pair is kept (weight 2), real ones
    // with weight 1, so Re(sum_j w_j V_j q_j) is the real state: with q = qr + i qi and
    // w V = Vr - i Vi, u = Vr qr + Vi qi (the real-output kernel, half the complex product).
    // The first m_active modes are propagated, the rest were dropped.
    Eigen::VectorXcd m_lambda, m_b;
    Eigen::VectorXd m_qr, m_qi;
    Eigen::MatrixXd m_Vur, m_Vui, m_Vvr, m_Vvi;  // displacement / velocity rows, weighted
    Eigen::MatrixXd m_Eur, m_Eui, m_Eabs;        // item rows of Vu; |w V| of the item rows
    Eigen::VectorXd m_dropped;                   // accumulated dropped bound per item
    Eigen::VectorXd m_qtmp;
    int m_active = 0;
    // dense form
    Eigen::MatrixXd m_A;
    Eigen::VectorXd m_B, m_z, m_ztmp;
    StepCache m_cache, m_piece;
    Eigen::VectorXd m_u, m_v, m_ue;
};

/// Relative bound on the item peaks that exact_peak gives up to dropped decayed modes
/// (ExactPropagator::drop_negligible_modes with the running peaks as the scale): far below
/// what any input is known to, and it keeps the cost per step flat over long windows.
constexpr double kModeDropTolerance = 1e-13;

/// Exact time history on t_k = k dt, k = 0..floor(t_end/dt + 1e-9).
TimeHistory exact_response(const System& system, const ImpactLoad& load, double dt, double t_end,
                           PropagatorKind kind = PropagatorKind::automatic);

/// Exact time history at the given increasing times t (t[0] >= 0).
TimeHistory exact_response_at(const System& system, const ImpactLoad& load,
                              const Eigen::VectorXd& t,
                              PropagatorKind kind = PropagatorKind::automatic);

/// Peak |u_r| of every item over the grid t_k = k dt up to t_end, without storing the history;
/// modes whose remaining contribution is below kModeDropTolerance of the running peaks are
/// dropped after the load ends, so each peak is within kModeDropTolerance (relative) of the
/// one with every mode kept.
Eigen::VectorXd exact_peak(const System& system, const ImpactLoad& load, double dt, double t_end,
                           PropagatorKind kind = PropagatorKind::automatic);

}  // namespace beamequip
