#include "beamequip/propagator.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "beamequip/modal.hpp"
#include "beamequip/validate.hpp"

namespace beamequip {

namespace {

using cd = std::complex<double>;

// psi0 = (e^z - 1)/z and psi1 = (e^z - 1 - z)/z^2 (times h and 1 respectively by the caller),
// by their Taylor series where the closed forms cancel.
void phi_functions(cd z, cd& e, cd& f0, cd& f1) {
    e = std::exp(z);
    if (std::abs(z) < 0.5) {
        // f0 = sum z^k/(k+1)!, f1 = sum z^k/(k+2)!; 0.5^18/18! < 1e-20.
        cd term0 = 1.0, term1 = 0.5;
        f0 = term0;
        f1 = term1;
        for (int k = 1; k < 18; ++k) {
            term0 *= z / static_cast<double>(k + 1);
            term1 *= z / static_cast<double>(k + 2);
            f0 += term0;
            f1 += term1;
        }
    } else {
        f0 = (e - 1.0) / z;
        f1 = (e - 1.0 - z) / (z * z);
    }
}

}  // namespace

ExactPropagator::ExactPropagator(const System& system, const ImpactLoad& load,
                                 PropagatorKind kind)
    : m_system(system), m_load(load), m_m(system.n_equipment()), m_N(system.n_dof()) {
    system.structure().check_point("load.x", load.x());
    const int N = m_N;
    const Eigen::VectorXd P = system.load_vector(load.x());
    m_u = Eigen::VectorXd::Zero(N);
    m_v = Eigen::VectorXd::Zero(N);
    m_ue = Eigen::VectorXd::Zero(m_m);

    m_modal = kind != PropagatorKind::dense;
    if (m_modal) {
        // Undamped real modes first (u = Phi eta, Phi^T M Phi = I), then the state
        // (omega eta, eta'): A_s = [0 W; -W -Phi^T C Phi] has norm ~ omega_max and, for light
        // damping, nearly orthogonal eigenvectors, so the complex eigen-solution keeps full
        // accuracy even when the beam frequencies span several decades.
        const ModalResult modes = exact_modes(system);
        const Eigen::MatrixXd& Phi = modes.shapes;
        const Eigen::VectorXd& W = modes.frequencies;
        Eigen::MatrixXd As = Eigen::MatrixXd::Zero(2 * N, 2 * N);
        As.topRightCorner(N, N) = W.asDiagonal();
        As.bottomLeftCorner(N, N) = -Eigen::MatrixXd(W.asDiagonal());
        As.bottomRightCorner(N, N) = -(Phi.transpose() * system.C() * Phi);
        Eigen::VectorXd Bs = Eigen::VectorXd::Zero(2 * N);
        Bs.tail(N) = Phi.transpose() * P;
        const Eigen::MatrixXd Phi_over_W = Phi * W.cwiseInverse().asDiagonal();
        Eigen::EigenSolver<Eigen::MatrixXd> es(As);
        bool ok = es.info() == Eigen::Success;
        if (ok) {
            const Eigen::MatrixXcd V = es.eigenvectors();
            const Eigen::VectorXcd lam = es.eigenvalues();
            Eigen::PartialPivLU<Eigen::MatrixXcd> lu(V);
            m_rcond = lu.rcond();
            const Eigen::VectorXcd b = lu.solve(Bs.cast<cd>());
            std::vector<int> keep;
            std::vector<double> w;
            double total = 0.0;
            for (int j = 0; j < 2 * N; ++j) {
                if (lam[j].imag() > 0.0) {
                    keep.push_back(j);
                    w.push_back(2.0);
                    total += 2.0;
                } else if (lam[j].imag() == 0.0) {
                    keep.push_back(j);
                    w.push_back(1.0);
                    total += 1.0;
                }
            }
            // The modal form loses about eps/rcond(V): near an exceptional point (a damped
            // tuned pair whose poles coalesce) V degenerates, and the dense exponential keeps
            // full accuracy instead.
            ok = total == 2.0 * N && m_rcond > 1e-4 && lam.allFinite();
            if (ok) {
                const int K = static_cast<int>(keep.size());
                m_lambda.resize(K);
                m_b.resize(K);
                m_w.resize(K);
                m_Vu.resize(N, K);
                m_Vv.resize(N, K);
                for (int k = 0; k < K; ++k) {
                    const int j = keep[k];
                    m_lambda[k] = lam[j];
                    m_b[k] = b[j];
                    m_w[k] = w[k];
                    // u = Phi W^-1 (omega eta), u' = Phi eta'
                    m_Vu.col(k) = w[k] * (Phi_over_W.cast<cd>() * V.col(j).head(N));
                    m_Vv.col(k) = w[k] * (Phi.cast<cd>() * V.col(j).tail(N));
                }
                m_q = Eigen::VectorXcd::Zero(K);
            }
        }
        if (!ok && kind == PropagatorKind::modal) {
            throw std::runtime_error(
                "exact propagator: the state matrix is (nearly) defective, rcond(V) = " +
                format_value(m_rcond) + "; use the dense kind");
        }
        m_modal = ok;
    }
    if (!m_modal) {
        const Eigen::VectorXd mi = system.mass_diagonal().cwiseInverse();
        m_A = Eigen::MatrixXd::Zero(2 * N, 2 * N);
        m_A.topRightCorner(N, N).setIdentity();
        m_A.bottomLeftCorner(N, N) = -(mi.asDiagonal() * system.K());
        m_A.bottomRightCorner(N, N) = -(mi.asDiagonal() * system.C());
        m_B = Eigen::VectorXd::Zero(2 * N);
        m_B.tail(N) = mi.cwiseProduct(P);
        m_z = Eigen::VectorXd::Zero(2 * N);
        m_ztmp = Eigen::VectorXd::Zero(2 * N);
    }
}

void ExactPropagator::prepare(double h, StepCache& c) const {
    c.h = h;
    if (m_modal) {
        const Eigen::Index K = m_lambda.size();
        c.e.resize(K);
        c.psi0.resize(K);
        c.psi1.resize(K);
        for (Eigen::Index k = 0; k < K; ++k) {
            cd e, f0, f1;
            phi_functions(m_lambda[k] * h, e, f0, f1);
            c.e[k] = e;
            c.psi0[k] = f0 * h;  // int_0^h e^{lambda (h - s)} ds
            c.psi1[k] = f1 * h;  // int_0^h e^{lambda (h - s)} (s / h) ds
        }
    } else {
        // d/ds (z, p, p') = [A B 0; 0 0 1; 0 0 0] (z, p, p'): its exponential carries the
        // state and both load gains exactly over a linear piece of p.
        const Eigen::Index n = m_A.rows();
        Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + 2, n + 2);
        aug.topLeftCorner(n, n) = m_A * h;
        aug.block(0, n, n, 1) = m_B * h;
        aug(n, n + 1) = h;
        const Eigen::MatrixXd E = aug.exp();
        c.Phi = E.topLeftCorner(n, n);
        c.Ga = E.block(0, n, n, 1);
        c.Gb = E.block(0, n + 1, n, 1) / h;  // gain of the slope (p1 - p0)/h, times h
    }
}

void ExactPropagator::advance_piece(double h, double p0, double p1, bool whole_step) {
    // Whole steps of the usual length reuse their exponentials; the pieces of a step that a
    // load knot splits are rare and get their own.
    // On a grid t_k = k dt the differences t_{k+1} - t_k wander from dt by ~k eps dt; reusing
    // the cached step within 1e-9 relative keeps the state at the sum of the cached steps,
    // which stays within ~k eps dt of t_k, i.e. round-off of the grid itself.
    StepCache& c = whole_step ? m_cache : m_piece;
    if (!(std::abs(h - c.h) <= 1e-9 * c.h)) prepare(h, c);
    if (m_modal) {
        m_q = c.e.cwiseProduct(m_q) + m_b.cwiseProduct(p0 * c.psi0 + (p1 - p0) * c.psi1);
    } else {
        m_ztmp.noalias() = c.Phi * m_z;
        m_z = m_ztmp + c.Ga * p0 + c.Gb * (p1 - p0);
    }
}

void ExactPropagator::advance_to(double t1) {
    if (!(t1 >= m_t)) fail("t", ">= the current time " + format_value(m_t), t1);
    if (t1 == m_t) return;
    const double h = t1 - m_t;
    const double tol = 1e-12 * std::max(h, 1e-300);
    const Eigen::VectorXd& knots = m_load.times();
    const double* begin = knots.data();
    const double* end = begin + knots.size();
    double a = m_t;
    for (const double* k = std::upper_bound(begin, end, a + tol); k != end && *k < t1 - tol; ++k) {
        const auto f = m_load.step_moments(a, *k);
        advance_piece(*k - a, f.first, f.second, false);
        a = *k;
    }
    const auto f = m_load.step_moments(a, t1);
    advance_piece(t1 - a, f.first, f.second, a == m_t);
    m_t = t1;
}

const Eigen::VectorXd& ExactPropagator::displacement() {
    if (m_modal) {
        m_u = (m_Vu * m_q).real();
    } else {
        m_u = m_z.head(m_N);
    }
    return m_u;
}

const Eigen::VectorXd& ExactPropagator::velocity() {
    if (m_modal) {
        m_v = (m_Vv * m_q).real();
    } else {
        m_v = m_z.tail(m_N);
    }
    return m_v;
}

const Eigen::VectorXd& ExactPropagator::equipment_displacement() {
    if (m_modal) {
        m_ue.noalias() = (m_Vu.topRows(m_m) * m_q).real();
    } else {
        m_ue = m_z.head(m_m);
    }
    return m_ue;
}

namespace {
int grid_steps(double dt, double t_end) {
    require_positive("dt", dt);
    require_finite("t_end", t_end);
    if (t_end < dt) fail("t_end", ">= dt (" + format_value(dt) + ")", t_end);
    return static_cast<int>(std::floor(t_end / dt + 1e-9));
}
}  // namespace

TimeHistory exact_response(const System& system, const ImpactLoad& load, double dt, double t_end,
                           PropagatorKind kind) {
    const int n = grid_steps(dt, t_end);
    Eigen::VectorXd t(n + 1);
    for (int k = 0; k <= n; ++k) t[k] = k * dt;
    return exact_response_at(system, load, t, kind);
}

TimeHistory exact_response_at(const System& system, const ImpactLoad& load,
                              const Eigen::VectorXd& t, PropagatorKind kind) {
    for (Eigen::Index k = 0; k < t.size(); ++k) {
        require_finite("t[" + std::to_string(k) + "]", t[k]);
        if (t[k] < 0.0) fail("t[" + std::to_string(k) + "]", ">= 0", t[k]);
        if (k > 0 && t[k] < t[k - 1]) {
            fail("t", "non-decreasing (t[" + std::to_string(k) + "] < t[" +
                          std::to_string(k - 1) + "])",
                 t[k]);
        }
    }
    ExactPropagator p(system, load, kind);
    TimeHistory h(system, t.size(), "exact");
    h.t = t;
    const Eigen::VectorXd minv = system.mass_diagonal().cwiseInverse();
    const Eigen::VectorXd P = system.load_vector(load.x());
    for (Eigen::Index k = 0; k < t.size(); ++k) {
        p.advance_to(t[k]);
        const Eigen::VectorXd& u = p.displacement();
        const Eigen::VectorXd& v = p.velocity();
        h.displacement.row(k) = u.transpose();
        h.velocity.row(k) = v.transpose();
        // Acceleration from the equation of motion with the load's right limit p(t+), the
        // convention of Newmark's recorded acceleration (0 at and after the last knot).
        const double p_right = t[k] >= load.duration() ? 0.0 : load.evaluate(t[k]);
        const Eigen::VectorXd rhs = P * p_right - system.C() * v - system.K() * u;
        h.acceleration.row(k) = minv.cwiseProduct(rhs).transpose();
    }
    return h;
}

Eigen::VectorXd exact_peak(const System& system, const ImpactLoad& load, double dt, double t_end,
                           PropagatorKind kind) {
    const int n = grid_steps(dt, t_end);
    ExactPropagator p(system, load, kind);
    Eigen::VectorXd peak = Eigen::VectorXd::Zero(system.n_equipment());
    for (int k = 1; k <= n; ++k) {
        p.advance_to(k * dt);
        peak = peak.cwiseMax(p.equipment_displacement().cwiseAbs());
    }
    return peak;
}

}  // namespace beamequip
