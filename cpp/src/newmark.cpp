#include "beamequip/newmark.hpp"

#include <cmath>
#include <stdexcept>

#include "beamequip/validate.hpp"

namespace beamequip {

void check_newmark_options(const System& system, const ImpactLoad& load,
                           const NewmarkOptions& o) {
    require_positive("dt", o.dt);
    require_finite("t_end", o.t_end);
    if (o.t_end < o.dt) fail("t_end", ">= dt (" + format_value(o.dt) + ")", o.t_end);
    require_positive("beta", o.beta);
    require_finite("gamma", o.gamma);
    if (o.gamma < 0.5) fail("gamma", ">= 0.5 (unconditionally unstable below)", o.gamma);
    system.structure().check_point("load.x", load.x());
}

NewmarkStepper::NewmarkStepper(const System& system, const ImpactLoad& load,
                               const NewmarkOptions& o)
    : m_system(system), m_load(load), m_dt(o.dt), m_beta(o.beta), m_gamma(o.gamma) {
    check_newmark_options(system, load, o);
    m_n_steps = static_cast<int>(std::floor(o.t_end / o.dt + 1e-9));
    const double b = m_beta, g = m_gamma, dt = m_dt;
    const int N = system.n_dof();
    m_mdiag = system.mass_diagonal();
    Eigen::MatrixXd keff = system.K() + (g / (b * dt)) * system.C();
    keff.diagonal() += m_mdiag / (b * dt * dt);
    m_llt.compute(keff);
    if (m_llt.info() != Eigen::Success) {
        throw std::runtime_error("newmark: the effective stiffness is not positive definite");
    }
    m_c_u = 1.0 / (b * dt * dt);
    m_c_v = 1.0 / (b * dt);
    m_c_a = 1.0 / (2.0 * b) - 1.0;
    m_d_u = g / (b * dt);
    m_d_v = g / b - 1.0;
    m_d_a = dt * (g / (2.0 * b) - 1.0);
    m_P = system.load_vector(load.x());
    m_minv_P = m_P.cwiseQuotient(m_mdiag);
    m_u = Eigen::VectorXd::Zero(N);
    m_v = Eigen::VectorXd::Zero(N);
    m_rhs.resize(N);
    m_tmp.resize(N);
    m_u_new.resize(N);
    // At rest: M a_0 = P f0 of the first step (p(0+) when no knot is inside it).
    m_f = load.step_moments(0.0, dt);
    m_a = m_minv_P * m_f.first;
}

void NewmarkStepper::step() {
    const std::pair<double, double> f = m_f;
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
    m_u = m_u_new;
    ++m_k;
    if (m_k < m_n_steps) {
        // The acceleration jumps with the load between steps: M (a+ - a-) = P (f0' - f1).
        m_f = m_load.step_moments(m_k * m_dt, (m_k + 1) * m_dt);
        m_a += m_minv_P * (m_f.first - f.second);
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
