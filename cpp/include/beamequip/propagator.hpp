#pragma once
/// \file propagator.hpp
/// Exact solution of Eq. 1.6 for piecewise-linear loads: state-space propagation.
///
/// The first-order form z = (u, u'), z' = A z + B p(t) with A = [0 I; -M^-1 K  -M^-1 C] and
/// B = (0, M^-1 P). The equipment damping is non-classical, so real modes do not decouple the
/// system; A is diagonalized once with complex modes, A = V diag(lambda) V^-1, and every modal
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
    dense       ///< augmented matrix exponential, O(N^2) per step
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
    /// Reciprocal condition estimate of the complex modal matrix V (1 = perfect).
    double modal_rcond() const { return m_rcond; }

private:
    struct StepCache {
        double h = -1.0;
        Eigen::VectorXcd e, psi0, psi1;  // modal: e^{lambda h}, (e-1)/lambda, (e-1-lambda h)/(lambda^2 h)
        Eigen::MatrixXd Phi;             // dense: e^{A h}
        Eigen::VectorXd Ga, Gb;          // dense: load gains for p0 and the slope
    };
    void prepare(double h, StepCache& c) const;
    void advance_piece(double h, double p0, double p1, bool whole_step);

    const System& m_system;
    const ImpactLoad& m_load;
    bool m_modal = true;
    double m_rcond = 1.0;
    double m_t = 0.0;
    int m_m = 0, m_N = 0;
    // modal form: only one eigenvalue of each conjugate pair is kept (weight 2), real ones
    // with weight 1, so Re(sum_j w_j V_j q_j) is the real state.
    Eigen::VectorXcd m_lambda, m_b, m_q;
    Eigen::VectorXd m_w;
    Eigen::MatrixXcd m_Vu, m_Vv;  // displacement / velocity rows of the kept modes, weighted
    // dense form
    Eigen::MatrixXd m_A;
    Eigen::VectorXd m_B, m_z, m_ztmp;
    StepCache m_cache, m_piece;
    Eigen::VectorXd m_u, m_v, m_ue;
};

/// Exact time history on t_k = k dt, k = 0..floor(t_end/dt + 1e-9).
TimeHistory exact_response(const System& system, const ImpactLoad& load, double dt, double t_end,
                           PropagatorKind kind = PropagatorKind::automatic);

/// Exact time history at the given increasing times t (t[0] >= 0).
TimeHistory exact_response_at(const System& system, const ImpactLoad& load,
                              const Eigen::VectorXd& t,
                              PropagatorKind kind = PropagatorKind::automatic);

/// Peak |u_r| of every item over the grid t_k = k dt up to t_end, without storing the history.
Eigen::VectorXd exact_peak(const System& system, const ImpactLoad& load, double dt, double t_end,
                           PropagatorKind kind = PropagatorKind::automatic);

}  // namespace beamequip
