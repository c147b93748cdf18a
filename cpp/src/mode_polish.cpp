#include "mode_polish.hpp"

#include <algorithm>
#include <cmath>

namespace beamequip::detail {

namespace {

using cd = std::complex<double>;

// kPolishSeparation, kPolishAcceptance, kPolishConverged, kPolishSweeps: constants.hpp

// max_k |v_k|² (squared magnitudes throughout: no hypot in the loops)
double max_norm(const Eigen::Ref<const Eigen::VectorXcd>& v) {
    double out = 0.0;
    for (Eigen::Index k = 0; k < v.size(); ++k) out = std::max(out, std::norm(v[k]));
    return out;
}

}  // namespace

ModePolish::ModePolish(const System& system)
    : m_m(system.n_equipment()),
      m_n(system.n_modes()),
      m_mass(system.n_equipment()),
      m_k(system.n_equipment()),
      m_c(system.n_equipment()),
      m_Omega(system.beam_frequencies()),
      m_zeta(system.damping_ratios()),
      m_phi(system.mode_shapes_at_items()),
      m_dense(system.n_dof()),
      m_w(system.n_equipment()),
      m_F(system.n_equipment()),
      m_d(system.n_dof()),
      m_solve(system.n_dof()) {
    for (int r = 0; r < m_m; ++r) {
        const Equipment& e = system.equipment()[static_cast<std::size_t>(r)];
        m_mass[r] = e.mass();
        m_k[r] = e.stiffness();
        m_c[r] = e.damping();
    }
}

bool ModePolish::polish(cd s, Eigen::Ref<Eigen::VectorXcd> y) {
    const int m = m_m, n = m_n;
    if (m == 0) return true;
    const cd s2 = s * s;
    const double abs_s = std::abs(s), abs_s2 = abs_s * abs_s;
    const double sep2 = kPolishSeparation * kPolishSeparation;
    Eigen::Index carrier = 0;
    double nearest = HUGE_VAL;  // the smallest |denominator|² / scale²
    auto classify = [&](Eigen::Index k, double scale) {
        const double rel2 = std::norm(m_d[k]) / (scale * scale);
        m_solve[k] = rel2 >= sep2;
        if (rel2 < nearest) {
            nearest = rel2;
            carrier = k;
        }
    };
    for (int r = 0; r < m; ++r) {
        const cd g = m_c[r] * s + m_k[r];
        m_d[r] = m_mass[r] * s2 + g;
        classify(r, m_mass[r] * abs_s2 + std::abs(g));
    }
    for (int i = 0; i < n; ++i) {
        const double W = m_Omega[i], c = 2.0 * m_zeta[i] * W;
        m_d[m + i] = s2 + c * s + W * W;
        classify(m + i, abs_s2 + c * abs_s + W * W);
    }
    if (!std::isfinite(nearest)) return false;
    m_solve[carrier] = false;
    const double top0 = max_norm(m_dense);
    if (!(top0 > 0.0)) return false;
    const double converged2 = kPolishConverged * kPolishConverged;
    bool converged = false;
    for (int sweep = 0; sweep < kPolishSweeps && !converged; ++sweep) {
        double moved = 0.0;  // the largest |change|² of the sweep
        // items from the beam: u_r = g_r w_r / (m_r s² + g_r)
        for (int r = 0; r < m; ++r) {
            cd w = 0.0;
            for (int i = 0; i < n; ++i) w += m_phi(r, i) * y[m + i];
            m_w[r] = w;
        }
        for (int r = 0; r < m; ++r) {
            if (m_solve[r]) {
                const cd u = (m_c[r] * s + m_k[r]) * m_w[r] / m_d[r];
                moved = std::max(moved, std::norm(u - y[r]));
                y[r] = u;
            }
            m_F[r] = s2 * m_mass[r] * y[r];  // the spring force on the beam, −g_r (u_r − w_r)
        }
        // beam modes from the items: D_i U_i = −Σ_r φ_i(x_r) s² m_r u_r
        for (int i = 0; i < n; ++i) {
            if (!m_solve[m + i]) continue;
            cd f = 0.0;
            for (int r = 0; r < m; ++r) f += m_phi(r, i) * m_F[r];
            const cd U = -f / m_d[m + i];
            moved = std::max(moved, std::norm(U - y[m + i]));
            y[m + i] = U;
        }
        converged = moved <= converged2 * max_norm(y);
    }
    double change = 0.0;
    for (Eigen::Index k = 0; k < y.size(); ++k)
        change = std::max(change, std::norm(y[k] - m_dense[k]));
    if (!converged || !(change <= kPolishAcceptance * kPolishAcceptance * top0)) {
        y = m_dense;
        return false;
    }
    return true;
}

cd ModePolish::polished_mode(cd s, Eigen::Ref<Eigen::VectorXcd> y, const Eigen::VectorXcd& P,
                             cd dense_factor) {
    m_dense = y;
    polish(s, y);
    const cd a = normalization(s, y);
    if (condition(s, y, a) >= kModalConditionFloor) return (y.transpose() * P)(0) / a;
    y = m_dense;
    return dense_factor;
}

cd ModePolish::normalization(cd s, const Eigen::Ref<const Eigen::VectorXcd>& y) const {
    const int m = m_m, n = m_n;
    // 2 s yᵀ M̄ y + yᵀ C̄ y, C̄ = diag(0, 2 ζ_i Ω_i) + Σ_r c_r w_r w_rᵀ, w_rᵀ y = u_r − w_r
    cd mass = 0.0, damping = 0.0;
    for (int r = 0; r < m; ++r) {
        mass += m_mass[r] * y[r] * y[r];
        cd w = 0.0;
        for (int i = 0; i < n; ++i) w += m_phi(r, i) * y[m + i];
        const cd stretch = y[r] - w;
        damping += m_c[r] * stretch * stretch;
    }
    for (int i = 0; i < n; ++i) {
        const cd U = y[m + i];
        mass += U * U;
        damping += 2.0 * m_zeta[i] * m_Omega[i] * U * U;
    }
    return 2.0 * s * mass + damping;
}

double ModePolish::condition(cd s, const Eigen::Ref<const Eigen::VectorXcd>& y, cd a) const {
    double weighted = 0.0;
    for (int r = 0; r < m_m; ++r) weighted += m_mass[r] * std::norm(y[r]);
    for (int i = 0; i < m_n; ++i) weighted += std::norm(y[m_m + i]);
    const double denominator = 2.0 * std::abs(s) * weighted;
    return denominator > 0.0 ? std::abs(a) / denominator : 0.0;
}

}  // namespace beamequip::detail
