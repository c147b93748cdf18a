#include "beamequip/newmark.hpp"

#include <cmath>
#include <stdexcept>

#include "beamequip/modal.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

void check_newmark_options(const System& system, const ImpactLoad& load,
                           const NewmarkOptions& o) {
    step_count(o.dt, o.t_end);
    require_positive("beta", o.beta);
    require_finite("gamma", o.gamma);
    if (o.gamma < 0.5) fail("gamma", ">= 0.5 (unconditionally unstable below)", o.gamma);
    system.structure().check_point("load.x", load.x());
    if (2.0 * o.beta < o.gamma) {
        // conditionally stable (linear acceleration, beta = 1/6, gamma = 1/2): the history grows
        // without bound once omega_max dt > 1/sqrt(gamma/2 - beta) (the undamped limit; damping
        // only raises it), and came out inf and NaN without a word
        const double limit = 1.0 / std::sqrt(0.5 * o.gamma - o.beta);
        const double w_max = exact_modes(system).frequencies.maxCoeff();
        if (o.dt * w_max > limit) {
            fail("dt",
                 "<= " + format_value(limit / w_max) + " (beta = " + format_value(o.beta) +
                     " < gamma/2 is stable only for omega_max dt <= 1/sqrt(gamma/2 - beta) = " +
                     format_value(limit) + ", omega_max = " + format_value(w_max) + " rad/s)",
                 o.dt);
        }
    }
}

NewmarkStepper::NewmarkStepper(const System& system, const ImpactLoad& load,
                               const NewmarkOptions& o)
    : m_system(system), m_load(load), m_dt(o.dt), m_beta(o.beta), m_gamma(o.gamma) {
    check_newmark_options(system, load, o);
    m_n_steps = step_count(o.dt, o.t_end);
    const double b = m_beta, g = m_gamma, dt = m_dt;
    const int N = system.n_dof();
    m_m = system.n_equipment();
    m_n = system.n_modes();
    m_structured = o.solver == NewmarkSolver::structured;
    m_mdiag = system.mass_diagonal();
    m_c_u = 1.0 / (b * dt * dt);
    m_c_v = 1.0 / (b * dt);
    m_c_a = 1.0 / (2.0 * b) - 1.0;
    m_d_u = g / (b * dt);
    m_d_v = g / b - 1.0;
    m_d_a = dt * (g / (2.0 * b) - 1.0);
    if (m_structured) {
        // The assembly of Eq. 1.6 (system.cpp): K̄ = diag(0, Omega^2) + sum_r k_r w_r w_r^T and
        // C̄ = diag(0, 2 zeta Omega) + sum_r c_r w_r w_r^T, w_r = e_r - (0, phi(x_r)). So
        // K_eff = K̄ + d_u C̄ + c_u M̄ = D + W S W^T with D = c_u M̄ + diag(0, Omega^2 +
        // d_u 2 zeta Omega) (positive: m_r > 0) and S = diag(k_r + d_u c_r) (positive: k_r > 0).
        // Woodbury: K_eff^-1 = D^-1 - D^-1 W G^-1 W^T D^-1 with the m x m capacitance
        // G = S^-1 + W^T D^-1 W, symmetric positive definite.
        m_phiT = system.mode_shapes_at_items().transpose();
        const Eigen::VectorXd& W = system.beam_frequencies();
        m_cdiag = Eigen::VectorXd::Zero(N);
        m_cdiag.tail(m_n) = 2.0 * system.damping_ratios().cwiseProduct(W);  // 2 zeta_i Omega_i
        Eigen::VectorXd deff = m_c_u * m_mdiag;
        deff.tail(m_n) += W.cwiseProduct(W) + m_d_u * m_cdiag.tail(m_n);
        m_inv_deff = deff.cwiseInverse();
        m_citem.resize(m_m);
        m_s_inv.resize(m_m);
        for (int r = 0; r < m_m; ++r) {
            const Equipment& e = system.equipment()[r];
            m_citem[r] = e.damping();
            m_s_inv[r] = 1.0 / (e.stiffness() + m_d_u * e.damping());
        }
        Eigen::MatrixXd cap =
            m_phiT.transpose() * m_inv_deff.tail(m_n).asDiagonal() * m_phiT;
        cap.diagonal() += m_s_inv + m_inv_deff.head(m_m);
        m_llt.compute(cap);
        m_ym.resize(m_m);
        m_gm.resize(m_m);
    } else {
        Eigen::MatrixXd keff = system.K() + m_d_u * system.C();
        keff.diagonal() += m_c_u * m_mdiag;
        m_llt.compute(keff);
    }
    if (m_llt.info() != Eigen::Success) {
        throw std::runtime_error("newmark: the effective stiffness is not positive definite");
    }
    m_P = system.load_vector(load.x());
    m_minv_P = m_P.cwiseQuotient(m_mdiag);
    m_load_end = load.duration();
    m_u = Eigen::VectorXd::Zero(N);
    m_v = Eigen::VectorXd::Zero(N);
    m_rhs.resize(N);
    m_tmp.resize(N);
    m_u_new.resize(N);
    // At rest: M a_0 = P f0 of the first step (p(0+) when no knot is inside it).
    m_f = load.step_moments(0.0, dt);
    m_a = m_minv_P * m_f.first;
}

void NewmarkStepper::step_structured(double f1) {
    // rhs = P f1 + M(c_u u + c_v v + c_a a) + C(d_u u + d_v v + d_a a) with C = C_d + W diag(c)
    // W^T, then u' = K_eff^-1 rhs with K_eff = D + W S W^T. Writing rhs = r + W y,
    // r = P f1 + M(...) + C_d(...) and y = c .* W^T(d_u u + d_v v + d_a a), Woodbury gives
    //   u' = D^-1 (r + W h),  h = G^-1 (S^-1 y - W^T D^-1 r),
    // because W^T D^-1 W = G - S^-1: element-wise passes over the N unknowns, three products
    // with the n x m matrix phi^T and an m x m solve.
    const Eigen::Index m = m_m, n = m_n;
    m_tmp = m_d_u * m_u + m_d_v * m_v + m_d_a * m_a;
    // C_d and P vanish on the item rows, so one expression serves all N rows.
    m_rhs = m_cdiag.cwiseProduct(m_tmp) +
            m_mdiag.cwiseProduct(m_c_u * m_u + m_c_v * m_v + m_c_a * m_a) + m_P * f1;
    m_u_new = m_rhs.cwiseProduct(m_inv_deff);  // D^-1 r
    if (m > 0) {
        // W^T t = t_items - phi t_beam
        m_ym = m_tmp.head(m);
        m_ym.noalias() -= m_phiT.transpose() * m_tmp.tail(n);
        m_gm = m_u_new.head(m);
        m_gm.noalias() -= m_phiT.transpose() * m_u_new.tail(n);
        m_gm = m_citem.cwiseProduct(m_ym).cwiseProduct(m_s_inv) - m_gm;
        m_llt.solveInPlace(m_gm);  // h
        // u' = D^-1 r + D^-1 W h
        m_u_new.head(m) += m_inv_deff.head(m).cwiseProduct(m_gm);
        m_rhs.tail(n).noalias() = m_phiT * m_gm;  // r is spent: reuse it for phi^T h
        m_u_new.tail(n) -= m_inv_deff.tail(n).cwiseProduct(m_rhs.tail(n));
    }
    // a' = c_u (u' - u) - c_v v - c_a a ; v' = v + dt((1 - g) a + g a')
    m_tmp = m_c_u * (m_u_new - m_u) - m_c_v * m_v - m_c_a * m_a;
    m_v += m_dt * ((1.0 - m_gamma) * m_a + m_gamma * m_tmp);
    m_a.swap(m_tmp);
    m_u.swap(m_u_new);
}

void NewmarkStepper::step() {
    const std::pair<double, double> f = m_f;
    if (m_structured) {
        step_structured(f.second);
    } else {
        // rhs = P f1 + M(c_u u + c_v v + c_a a) + C(d_u u + d_v v + d_a a)
        m_tmp = m_d_u * m_u + m_d_v * m_v + m_d_a * m_a;
        m_rhs.noalias() = m_system.C() * m_tmp;
        m_rhs += m_mdiag.cwiseProduct(m_c_u * m_u + m_c_v * m_v + m_c_a * m_a);
        m_rhs += m_P * f.second;
        m_u_new = m_rhs;
        m_llt.matrixL().solveInPlace(m_u_new);
        m_llt.matrixU().solveInPlace(m_u_new);
        // a' = c_u (u' - u) - c_v v - c_a a ; v' = v + dt((1 - g) a + g a')
        m_tmp = m_c_u * (m_u_new - m_u) - m_c_v * m_v - m_c_a * m_a;
        m_v += m_dt * ((1.0 - m_gamma) * m_a + m_gamma * m_tmp);
        m_a = m_tmp;
        m_u.swap(m_u_new);
    }
    ++m_k;
    if (m_k < m_n_steps) {
        // The acceleration jumps with the load between steps: M (a+ - a-) = P (f0' - f1).
        // After the last knot p = 0: no moments to integrate, no jump.
        const double t = m_k * m_dt;
        m_f = t < m_load_end ? m_load.step_moments(t, (m_k + 1) * m_dt)
                             : std::pair<double, double>(0.0, 0.0);
        if (m_f.first != f.second) m_a += m_minv_P * (m_f.first - f.second);
    }
}

TimeHistory newmark(const System& system, const ImpactLoad& load, const NewmarkOptions& o) {
    NewmarkStepper s(system, load, o);
    const int nt = s.n_steps() + 1, N = system.n_dof();
    TimeHistory h(system, nt, "newmark");
    // Column per step while stepping (contiguous writes), transposed once at the end.
    Eigen::MatrixXd u(N, nt), v(N, nt), a(N, nt);
    for (int k = 0; k < nt; ++k) {
        if (k > 0) s.step();
        h.t[k] = k * o.dt;
        u.col(k) = s.displacement();
        v.col(k) = s.velocity();
        a.col(k) = s.acceleration();
    }
    h.displacement = u.transpose();
    h.velocity = v.transpose();
    h.acceleration = a.transpose();
    return h;
}

Eigen::VectorXd newmark_peak(const System& system, const ImpactLoad& load,
                             const NewmarkOptions& o) {
    NewmarkStepper s(system, load, o);
    const int m = system.n_equipment();
    Eigen::VectorXd peak = Eigen::VectorXd::Zero(m);
    for (int k = 0; k < s.n_steps(); ++k) {
        s.step();
        peak = peak.cwiseMax(s.displacement().head(m).cwiseAbs());
    }
    return peak;
}

}  // namespace beamequip
