#include "beamequip/propagator.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "beamequip/modal.hpp"
#include "beamequip/validate.hpp"
#include "mode_polish.hpp"

namespace beamequip {

namespace {

using cd = std::complex<double>;

// e^A through a diagonal similarity with powers of two (exact), B = D⁻¹ A D with each row's
// and column's off-diagonal 1-norms brought within a factor of 2 of each other, e^A =
// D e^B D⁻¹. The state matrix mixes displacements and velocities (scales apart by the
// frequencies, up to Ω_n ~ 1e5 on a 30-mode cantilever) and an item the beam barely moves
// couples by 1e-11: unbalanced, the scaling and squaring amplifies the large entries'
// round-off into the small ones (1.4e-7 of an item's peak over 12 000 steps on
// ExactPropagator.KeepsTheDigitsOfAnItemTheBeamBarelyMoves's cantilever).
Eigen::MatrixXd balanced_exp(const Eigen::MatrixXd& A) {
    const Eigen::Index n = A.rows();
    Eigen::MatrixXd B = A;
    Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
    for (int sweep = 0; sweep < 100; ++sweep) {
        bool done = true;
        for (Eigen::Index i = 0; i < n; ++i) {
            double c = B.col(i).cwiseAbs().sum() - std::abs(B(i, i));
            double r = B.row(i).cwiseAbs().sum() - std::abs(B(i, i));
            if (c == 0.0 || r == 0.0) continue;
            const double total = c + r;
            double f = 1.0;
            while (c < 0.5 * r) c *= 2.0, r *= 0.5, f *= 2.0;
            while (c >= 2.0 * r) c *= 0.5, r *= 2.0, f *= 0.5;
            if (c + r < 0.95 * total) {
                done = false;
                d[i] *= f;
                B.col(i) *= f;
                B.row(i) /= f;
            }
        }
        if (done) break;
    }
    const Eigen::MatrixXd E = B.exp();
    return d.asDiagonal() * E * d.cwiseInverse().asDiagonal();
}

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

// The complex modes kept by the modal form: one of each conjugate pair (weight 2) and the real
// ones (weight 1). In undamped modal coordinates eta (u = Phi eta): mode j contributes
// Pu_j q_j to eta (and lambda_j Pu_j q_j to eta'), with q_j' = lambda_j q_j + b_j p(t).
struct ModalSet {
    Eigen::VectorXcd lambda, b;
    Eigen::MatrixXcd Pu;  // (N, K)
    std::vector<double> weight;
    double rcond = 0.0;  // of the eigenvector set (1 = orthogonal, 0 = defective)
};

// The general set-up: the complex eigen-solution of the 2N x 2N state matrix in the state
// (omega eta, eta'): A_s = [0 W; -W -Phi^T C Phi] has norm ~ omega_max and, for light damping,
// nearly orthogonal eigenvectors, so it keeps full accuracy even when the beam frequencies
// span several decades. O((2N)^3). False if the solver fails or the modes are incomplete.
bool general_modes(const Eigen::MatrixXd& D, const Eigen::VectorXd& W, const Eigen::VectorXd& f,
                   ModalSet& out) {
    const Eigen::Index N = W.size();
    Eigen::MatrixXd As = Eigen::MatrixXd::Zero(2 * N, 2 * N);
    As.topRightCorner(N, N) = W.asDiagonal();
    As.bottomLeftCorner(N, N) = -Eigen::MatrixXd(W.asDiagonal());
    As.bottomRightCorner(N, N) = -D;
    Eigen::VectorXd Bs = Eigen::VectorXd::Zero(2 * N);
    Bs.tail(N) = f;
    Eigen::EigenSolver<Eigen::MatrixXd> es(As);
    if (es.info() != Eigen::Success) return false;
    const Eigen::MatrixXcd V = es.eigenvectors();
    const Eigen::VectorXcd lam = es.eigenvalues();
    Eigen::PartialPivLU<Eigen::MatrixXcd> lu(V);
    out.rcond = lu.rcond();
    const Eigen::VectorXcd b = lu.solve(Bs.cast<cd>());
    std::vector<Eigen::Index> keep;
    double total = 0.0;
    for (Eigen::Index j = 0; j < 2 * N; ++j) {
        if (lam[j].imag() >= 0.0) {
            keep.push_back(j);
            out.weight.push_back(lam[j].imag() > 0.0 ? 2.0 : 1.0);
            total += out.weight.back();
        }
    }
    if (!(total == 2.0 * N && lam.allFinite())) return false;
    const Eigen::Index K = static_cast<Eigen::Index>(keep.size());
    out.lambda.resize(K);
    out.b.resize(K);
    out.Pu.resize(N, K);
    const Eigen::VectorXcd w_inv = W.cwiseInverse().cast<cd>();
    for (Eigen::Index k = 0; k < K; ++k) {
        out.lambda[k] = lam[keep[k]];
        out.b[k] = b[keep[k]];
        out.Pu.col(k) = w_inv.cwiseProduct(V.col(keep[k]).head(N));  // eta = (omega eta)/omega
    }
    return true;
}

// The structured set-up, for C = Zc Zc^T of rank m in modal coordinates (the dampers of the
// items, no beam damping): eta'' + Zc Zc^T eta' + W^2 eta = f p. An eigenvalue lambda near the
// undamped i omega_j, with d_i = lambda^2 + omega_i^2 and z_i the i-th row of Zc, satisfies
// (matrix determinant lemma on F(lambda) = I + lambda sum_i z_i z_i^T / d_i)
//   g_j(lambda) = d_j + lambda z_j^T A_j^-1 z_j = 0,   A_j = I + lambda sum_{i != j} z_i z_i^T / d_i,
// analytic near i omega_j; Newton from the first-order lambda = i omega_j - |z_j|^2/2. The
// eigenvector has eta_j = 1 and eta_i = -lambda z_i^T y / d_i (y = A_j^-1 z_j), the
// normalization a = eta^T (2 lambda + C) eta gives b = eta^T f / a (Pu = eta / sqrt(a) and
// b = Pu^T f, the symmetric quadratic eigenproblem's modal superposition). O(N^2 m^2) in all.
// The result is verified (every root converged, in the upper half plane, distinct; the
// completeness identities sum_j 2 Re(lambda_j Pu_j Pu_j^T) = I and sum_j 2 Re(Pu_j Pu_j^T) = 0
// applied to f and to a second vector) and false is returned where it does not hold (a
// root missed or found twice, an overdamped or nearly defective mode): then the general
// set-up runs.
bool structured_modes(const Eigen::MatrixXd& Zc, const Eigen::VectorXd& W,
                      const Eigen::VectorXd& f, ModalSet& out) {
    const Eigen::Index N = W.size(), m = Zc.cols();
    out.lambda.resize(N);
    out.b.resize(N);
    out.Pu.resize(N, N);
    out.weight.assign(static_cast<std::size_t>(N), 2.0);
    out.rcond = 1.0;
    const Eigen::VectorXd w2 = W.cwiseProduct(W);
    const Eigen::MatrixXcd Zcc = Zc.cast<cd>();
    Eigen::VectorXcd d(N), eta(N);
    Eigen::MatrixXcd A(m, m), R(m, m), R1(m, m);
    std::vector<Eigen::MatrixXcd> outer(static_cast<std::size_t>(N));  // z_i z_i^T
    for (Eigen::Index i = 0; i < N; ++i) {
        outer[i] = Zcc.row(i).transpose() * Zcc.row(i);
    }
    for (Eigen::Index j = 0; j < N; ++j) {
        const Eigen::VectorXcd zj = Zcc.row(j).transpose();
        const double zz = Zc.row(j).squaredNorm();
        cd lam(-0.5 * zz, W[j]);
        bool converged = zz == 0.0;  // an uncoupled mode stays undamped: exactly i omega_j
        Eigen::VectorXcd y = Eigen::VectorXcd::Zero(m);
        for (int it = 0; it < 50 && !converged; ++it) {
            // A = I + lambda R, R = sum_{i != j} z_i z_i^T / d_i; R1 = dR/dlambda
            d = (lam * lam + w2.array().cast<cd>()).matrix();
            A.setIdentity();
            R.setZero();
            R1.setZero();
            for (Eigen::Index i = 0; i < N; ++i) {
                if (i == j) continue;
                R += outer[i] / d[i];
                R1 -= outer[i] * (2.0 * lam / (d[i] * d[i]));
            }
            A += lam * R;
            const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(A);
            y = lu.solve(zj);
            const cd dj = lam * lam + w2[j];
            const cd g = dj + lam * (zj.transpose() * y)(0);
            // g' = 2 lambda + z^T A^-1 z - lambda z^T A^-1 (R + lambda R1) A^-1 z
            const Eigen::VectorXcd t = (R + lam * R1) * y;
            const cd gp = 2.0 * lam + (zj.transpose() * y)(0) - lam * (y.transpose() * t)(0);
            const cd step = g / gp;
            lam -= step;
            converged = std::abs(step) <= 1e-15 * std::abs(lam);
        }
        if (!converged || !(lam.imag() > 0.0) || !std::isfinite(lam.real())) return false;
        // eigenvector at the converged lambda
        d = (lam * lam + w2.array().cast<cd>()).matrix();
        if (zz != 0.0) {
            A.setIdentity();
            for (Eigen::Index i = 0; i < N; ++i) {
                if (i != j) A += outer[i] * (lam / d[i]);
            }
            y = A.partialPivLu().solve(zj);
        }
        for (Eigen::Index i = 0; i < N; ++i) {
            eta[i] = i == j ? cd(1.0) : -lam * (Zcc.row(i) * y)(0) / d[i];
        }
        const Eigen::VectorXcd Zt = Zcc.transpose() * eta;
        const cd ee = (eta.transpose() * eta)(0);
        const cd a = 2.0 * lam * ee + (Zt.transpose() * Zt)(0);
        out.rcond = std::min(out.rcond, std::abs(a) / (2.0 * std::abs(lam) * eta.squaredNorm()));
        const cd s = std::sqrt(a);
        out.lambda[j] = lam;
        out.Pu.col(j) = eta / s;
        out.b[j] = (out.Pu.col(j).transpose() * f.cast<cd>())(0);
    }
    // Distinct roots (each undamped mode gave its own) and completeness.
    for (Eigen::Index j = 0; j < N; ++j) {
        for (Eigen::Index k = j + 1; k < N; ++k) {
            if (std::abs(out.lambda[j] - out.lambda[k]) <= 1e-9 * std::abs(out.lambda[j])) {
                return false;
            }
        }
    }
    Eigen::VectorXd r2(N);
    for (Eigen::Index i = 0; i < N; ++i) r2[i] = std::cos(1.0 + 2.0 * static_cast<double>(i));
    const Eigen::VectorXd& r2c = r2;
    for (const Eigen::VectorXd* r : {&f, &r2c}) {
        const double rn = r->norm();
        if (rn == 0.0) continue;
        const Eigen::VectorXcd c = out.Pu.transpose() * r->cast<cd>();  // Pu_j^T r
        const Eigen::VectorXd s0 = 2.0 * (out.Pu * c).real();
        const Eigen::VectorXd s1 = 2.0 * (out.Pu * out.lambda.cwiseProduct(c)).real();
        // scale of the terms of the first sum: sum_j 2 |Pu_j| |Pu_j^T r|
        double scale = 0.0;
        for (Eigen::Index k = 0; k < N; ++k) scale += 2.0 * out.Pu.col(k).norm() * std::abs(c[k]);
        if (!((s1 - *r).norm() <= 1e-9 * rn) || !(s0.norm() <= 1e-9 * scale)) return false;
    }
    return true;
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
        // Undamped real modes first (u = Phi eta, Phi^T M Phi = I), then the complex modes
        // of eta'' + Phi^T C Phi eta' + W^2 eta = Phi^T P p.
        const ModalResult modes = exact_modes(system);
        const Eigen::MatrixXd& Phi = modes.shapes;
        const Eigen::VectorXd& W = modes.frequencies;
        const Eigen::VectorXd f = Phi.transpose() * P;
        ModalSet ms;
        bool ok = false;
        if (kind != PropagatorKind::modal_general && system.damping_ratios().isZero(0.0)) {
            // An undamped structure: C = sum_r c_r w_r w_r^T, w_r = e_r - (0, phi(x_r))
            // (system.cpp): rank m.
            const int m = m_m, n = system.n_modes();
            Eigen::MatrixXd Wc = Eigen::MatrixXd::Zero(N, m);
            for (int r = 0; r < m; ++r) {
                Wc(r, r) = 1.0;
                Wc.col(r).tail(n) = -system.mode_shapes_at_items().row(r).transpose();
                Wc.col(r) *= std::sqrt(system.equipment()[r].damping());
            }
            ok =
                structured_modes(Phi.transpose() * Wc, W, f, ms) && ms.rcond > kModalConditionFloor;
            if (ok) m_setup = "structured";
        }
        if (!ok) {
            ms = ModalSet();
            ok = general_modes(Phi.transpose() * system.C() * Phi, W, f, ms);
            if (ok) m_setup = "general";
        }
        m_rcond = ms.rcond;
        // The modal form loses about eps/rcond(V): near an exceptional point (a damped
        // tuned pair whose poles coalesce) V degenerates, and the dense exponential keeps
        // full accuracy instead.
        ok = ok && m_rcond > kModalConditionFloor;
        if (ok) {
            const int K = static_cast<int>(ms.lambda.size());
            const int m = m_m;
            m_lambda = ms.lambda;
            m_b = ms.b;
            // u = Phi eta, u' = Phi eta'; Re(w V q) = Vr qr + Vi qi with w V = Vr - i Vi.
            const Eigen::VectorXd w =
                Eigen::Map<const Eigen::VectorXd>(ms.weight.data(), K);
            // The modes in Eq. 1.6 unknowns, each polished with its load factor
            // (ModePolish::polished_mode); the velocity rows are λ_j times them.
            Eigen::MatrixXcd Y = Phi.cast<cd>() * ms.Pu;
            detail::ModePolish polish(system);
            const Eigen::VectorXcd Pc = P.cast<cd>();
            for (int k = 0; k < K; ++k)
                m_b[k] = polish.polished_mode(m_lambda[k], Y.col(k), Pc, m_b[k]);
            const Eigen::MatrixXcd Vu = Y * w.asDiagonal();
            const Eigen::MatrixXcd Vv = Y * m_lambda.cwiseProduct(w.cast<cd>()).asDiagonal();
            m_Vur = Vu.real();
            m_Vui = -Vu.imag();
            m_Vvr = Vv.real();
            m_Vvi = -Vv.imag();
            m_Eur = m_Vur.topRows(m);
            m_Eui = m_Vui.topRows(m);
            m_Eabs = (m_Eur.array().square() + m_Eui.array().square()).sqrt().matrix();
            m_qr = Eigen::VectorXd::Zero(K);
            m_qi = Eigen::VectorXd::Zero(K);
            m_qtmp = Eigen::VectorXd::Zero(K);
            m_dropped = Eigen::VectorXd::Zero(m);
            m_active = K;
        }
        if (!ok && (kind == PropagatorKind::modal || kind == PropagatorKind::modal_general)) {
            throw std::runtime_error(
                "exact propagator: the state matrix is (nearly) defective, rcond(V) = " +
                format_value(m_rcond) + "; use the dense kind");
        }
        m_modal = ok;
        if (!ok) m_setup.clear();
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
        for (Eigen::VectorXd* v : {&c.er, &c.ei, &c.g0r, &c.g0i, &c.g1r, &c.g1i}) v->resize(K);
        for (Eigen::Index k = 0; k < m_active; ++k) {  // dropped modes are never advanced again
            cd e, f0, f1;
            phi_functions(m_lambda[k] * h, e, f0, f1);
            // int_0^h e^{lambda (h - s)} ds = f0 h, int_0^h e^{lambda (h - s)} (s / h) ds = f1 h
            const cd g0 = m_b[k] * (f0 * h), g1 = m_b[k] * (f1 * h);
            c.er[k] = e.real();
            c.ei[k] = e.imag();
            c.g0r[k] = g0.real();
            c.g0i[k] = g0.imag();
            c.g1r[k] = g1.real();
            c.g1i[k] = g1.imag();
        }
    } else {
        // d/ds (z, p, p') = [A B 0; 0 0 1; 0 0 0] (z, p, p'): its exponential carries the
        // state and both load gains exactly over a linear piece of p.
        const Eigen::Index n = m_A.rows();
        Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + 2, n + 2);
        aug.topLeftCorner(n, n) = m_A * h;
        aug.block(0, n, n, 1) = m_B * h;
        aug(n, n + 1) = h;
        const Eigen::MatrixXd E = balanced_exp(aug);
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
        // q <- e q + g0 p0 + g1 (p1 - p0) over the active modes, in real arithmetic
        const Eigen::Index K = m_active;
        auto qr = m_qr.head(K).array(), qi = m_qi.head(K).array();
        const auto er = c.er.head(K).array(), ei = c.ei.head(K).array();
        const double d = p1 - p0;
        if (p0 == 0.0 && d == 0.0) {  // free vibration
            m_qtmp.head(K).array() = er * qr - ei * qi;
            qi = er * qi + ei * qr;
        } else {
            m_qtmp.head(K).array() =
                er * qr - ei * qi + c.g0r.head(K).array() * p0 + c.g1r.head(K).array() * d;
            qi = er * qi + ei * qr + c.g0i.head(K).array() * p0 + c.g1i.head(K).array() * d;
        }
        qr = m_qtmp.head(K).array();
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
        const Eigen::Index K = m_active;
        m_u.noalias() = m_Vur.leftCols(K) * m_qr.head(K);
        m_u.noalias() += m_Vui.leftCols(K) * m_qi.head(K);
    } else {
        m_u = m_z.head(m_N);
    }
    return m_u;
}

const Eigen::VectorXd& ExactPropagator::velocity() {
    if (m_modal) {
        const Eigen::Index K = m_active;
        m_v.noalias() = m_Vvr.leftCols(K) * m_qr.head(K);
        m_v.noalias() += m_Vvi.leftCols(K) * m_qi.head(K);
    } else {
        m_v = m_z.tail(m_N);
    }
    return m_v;
}

const Eigen::VectorXd& ExactPropagator::equipment_displacement() {
    if (m_modal) {
        const Eigen::Index K = m_active;
        m_ue.noalias() = m_Eur.leftCols(K) * m_qr.head(K);
        m_ue.noalias() += m_Eui.leftCols(K) * m_qi.head(K);
    } else {
        m_ue = m_z.head(m_m);
    }
    return m_ue;
}

void ExactPropagator::swap_modes(int i, int j) {
    if (i == j) return;
    std::swap(m_lambda[i], m_lambda[j]);
    std::swap(m_b[i], m_b[j]);
    std::swap(m_qr[i], m_qr[j]);
    std::swap(m_qi[i], m_qi[j]);
    for (Eigen::MatrixXd* M : {&m_Vur, &m_Vui, &m_Vvr, &m_Vvi, &m_Eur, &m_Eui, &m_Eabs}) {
        M->col(i).swap(M->col(j));
    }
    for (StepCache* c : {&m_cache, &m_piece}) {
        if (c->er.size() != m_lambda.size()) continue;  // never prepared
        for (Eigen::VectorXd* v : {&c->er, &c->ei, &c->g0r, &c->g0i, &c->g1r, &c->g1i}) {
            std::swap((*v)[i], (*v)[j]);
        }
    }
}

int ExactPropagator::drop_negligible_modes(const Eigen::VectorXd& item_scale, double tolerance) {
    if (!m_modal || m_t < m_load.duration()) return 0;
    if (item_scale.size() != m_m) {
        fail("item_scale", "of length n_equipment (" + std::to_string(m_m) + ")",
             static_cast<double>(item_scale.size()));
    }
    int dropped = 0;
    for (int j = 0; j < m_active;) {
        // p = 0 from here on: q_j(t) = q_j e^{lambda_j t}, |.| <= |q_j| when Re lambda_j <= 0.
        const double qa = std::hypot(m_qr[j], m_qi[j]);
        bool ok = m_lambda[j].real() <= 0.0;
        for (int r = 0; ok && r < m_m; ++r) {
            ok = m_dropped[r] + m_Eabs(r, j) * qa <= tolerance * item_scale[r];
        }
        if (!ok) {
            ++j;
            continue;
        }
        for (int r = 0; r < m_m; ++r) m_dropped[r] += m_Eabs(r, j) * qa;
        --m_active;
        swap_modes(j, m_active);
        ++dropped;
    }
    return dropped;
}

TimeHistory exact_response(const System& system, const ImpactLoad& load, double dt, double t_end,
                           PropagatorKind kind) {
    const int n = step_count(dt, t_end);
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
    const int n = step_count(dt, t_end);
    ExactPropagator p(system, load, kind);
    Eigen::VectorXd peak = Eigen::VectorXd::Zero(system.n_equipment());
    for (int k = 1; k <= n; ++k) {
        p.advance_to(k * dt);
        peak = peak.cwiseMax(p.equipment_displacement().cwiseAbs());
        // Decayed modes (subnormal numbers soon after) cost as much as live ones: drop them
        // once their whole future is below the tolerance of the running peaks. O(m N) per
        // call, so every 64 steps.
        if (k % 64 == 0) p.drop_negligible_modes(peak, kModeDropTolerance);
    }
    return peak;
}

}  // namespace beamequip
