#pragma once
/// \file newmark.hpp
/// Implicit Newmark integration of Eq. 1.6 with a constant step and moment-exact loads.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <utility>

#include "beamequip/history.hpp"
#include "beamequip/load.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// How a Newmark step solves K_eff du = r. Both run the same algorithm (the same recurrence,
/// the same loads); they differ only in the linear algebra, so their results agree to round-off.
enum class NewmarkSolver {
    /// M̄ diagonal; C̄, K̄ and K_eff each a diagonal plus sum_r s_r w_r w_r^T with
    /// w_r = e_r - (0, phi(x_r)) (Eq. 1.6): products and the solve (Woodbury, an m x m
    /// Cholesky factor) in O(m N) per step.
    structured,
    /// Dense Cholesky of K_eff and a dense C̄ product, O(N^2) per step (the test oracle).
    dense
};

/// Parameters of a constant-step Newmark run.
struct NewmarkOptions {
    double dt = 1e-4;     ///< step [s], > 0
    double t_end = 1.0;   ///< end time [s], >= dt; n_steps = floor(t_end/dt + 1e-9)
    double beta = 0.25;   ///< Newmark beta, > 0 (0.25: average acceleration)
    double gamma = 0.5;   ///< Newmark gamma, >= 0.5 for stability (0.5: no numerical damping)
    NewmarkSolver solver = NewmarkSolver::structured;  ///< linear algebra of the step
};

/// One Newmark integrator on one System and load: the effective stiffness is factored once in
/// the constructor (structured: an m x m capacitance matrix; dense: the N x N K_eff); step()
/// allocates nothing.
///
/// Loads enter through ImpactLoad::step_moments: each step's force is the linear function with
/// the exact impulse and first moment of p(t) over the step, and the acceleration jumps with the
/// load between steps (M Δa = P Δp), so jumps at or between grid points lose no impulse.
class NewmarkStepper {
public:
    NewmarkStepper(const System& system, const ImpactLoad& load, const NewmarkOptions& options);

    /// Advance from t_k to t_{k+1}.
    void step();
    int n_steps() const { return m_n_steps; }
    int step_index() const { return m_k; }
    double time() const { return m_k * m_dt; }
    const Eigen::VectorXd& displacement() const { return m_u; }
    const Eigen::VectorXd& velocity() const { return m_v; }
    const Eigen::VectorXd& acceleration() const { return m_a; }

private:
    // One structured step (O(m N), see newmark.cpp) with the load value f1 at its end.
    void step_structured(double f1);

    const System& m_system;
    const ImpactLoad& m_load;
    double m_dt, m_beta, m_gamma;
    int m_n_steps, m_k = 0;
    int m_m = 0, m_n = 0;
    bool m_structured = true;
    double m_load_end = 0.0;  // p = 0 from here on: no moments to integrate
    Eigen::LLT<Eigen::MatrixXd> m_llt;  // dense: K_eff; structured: the capacitance matrix
    Eigen::MatrixXd m_phiT;             // structured: phi_i(x_r), (n, m)
    Eigen::VectorXd m_cdiag;            // structured: diagonal part of C̄ (beam damping)
    Eigen::VectorXd m_citem;            // structured: c_r of the rank-m part of C̄
    Eigen::VectorXd m_s_inv;            // structured: 1 / (k_r + d_u c_r)
    Eigen::VectorXd m_inv_deff;         // structured: 1 / diagonal part of K_eff
    Eigen::VectorXd m_ym, m_gm;         // structured: m-vectors of the step
    Eigen::VectorXd m_P, m_minv_P, m_mdiag;
    Eigen::VectorXd m_u, m_v, m_a, m_rhs, m_tmp, m_u_new;
    std::pair<double, double> m_f;  // (f0, f1) of the next step
    double m_c_u, m_c_v, m_c_a;  // M-side coefficients
    double m_d_u, m_d_v, m_d_a;  // C-side coefficients
};

/// Validate (dt, t_end, beta, gamma) and the load position; throws std::invalid_argument.
void check_newmark_options(const System& system, const ImpactLoad& load,
                           const NewmarkOptions& options);

/// Full time history by Newmark (stored at every step).
TimeHistory newmark(const System& system, const ImpactLoad& load, const NewmarkOptions& options);

/// Peak |u_r| of every item over 0 <= t <= t_end by Newmark, without storing the history
/// (O(N) memory) [length].
Eigen::VectorXd newmark_peak(const System& system, const ImpactLoad& load,
                             const NewmarkOptions& options);

}  // namespace beamequip
