#include "mode_polish.hpp"

#include <algorithm>
#include <cmath>

#include "characteristic.hpp"

namespace beamequip::detail {

namespace {

using cd = std::complex<double>;

// kPolishSeparation, kPolishAcceptance: constants.hpp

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
      m_g(system.n_equipment()),
      m_d(system.n_dof()),
      m_inv_d(system.n_modes()),
      m_H(system.n_equipment(), system.n_equipment()),
      m_solve(system.n_dof()) {
    m_index.reserve(static_cast<std::size_t>(m_m));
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
    // The carrier is the mode's largest entry in the mass metric, √M̄_kk |y_k|, the one the
    // dense solution holds best, and it is kept. Every other entry is solved from its row
    // where that costs less than the dense solution's round-off: the row passes its inputs'
    // relative error on amplified by 1/rel (rel its denominator against its terms), while the
    // dense entry is off by about eps of the largest, eps · top / |y_k| of itself. So an
    // entry is solved if rel ≥ kPolishSeparation · min(1, √M̄_kk |y_k| / top): an entry of
    // the mode's size only off resonance by 1e-3, a tiny one (an item the beam barely moves)
    // however near its own resonance it is.
    Eigen::Index carrier = 0;
    double top_weighted = 0.0;  // max_k M̄_kk |y_k|²
    for (int r = 0; r < m; ++r) {
        const double w2 = m_mass[r] * std::norm(m_dense[r]);
        if (w2 > top_weighted) top_weighted = w2, carrier = r;
    }
    for (int i = 0; i < n; ++i) {
        const double w2 = std::norm(m_dense[m + i]);
        if (w2 > top_weighted) top_weighted = w2, carrier = m + i;
    }
    if (!(top_weighted > 0.0) || !std::isfinite(top_weighted)) return false;
    auto classify = [&](Eigen::Index k, double scale, double weighted2) {
        const double rel2 = std::norm(m_d[k]) / (scale * scale);
        m_solve[k] = rel2 > 0.0 && rel2 >= sep2 * std::min(1.0, weighted2 / top_weighted);
    };
    for (int r = 0; r < m; ++r) {
        m_g[r] = m_c[r] * s + m_k[r];
        m_d[r] = m_mass[r] * s2 + m_g[r];
        classify(r, m_mass[r] * abs_s2 + std::abs(m_g[r]), m_mass[r] * std::norm(m_dense[r]));
    }
    for (int i = 0; i < n; ++i) {
        const double W = m_Omega[i], c = 2.0 * m_zeta[i] * W;
        m_d[m + i] = s2 + c * s + W * W;
        classify(m + i, abs_s2 + c * abs_s + W * W, std::norm(m_dense[m + i]));
    }
    m_solve[carrier] = false;
    const double top0 = max_norm(m_dense);
    if (!(top0 > 0.0)) return false;

    // The solved beam modes follow from the items, U_i = −s² Σ_q φ_i(x_q) m_q u_q / D_i, so
    // the beam under item r is w_r = (kept modes' part) − s² Σ_q H_rq m_q u_q, with
    // H_rq = Σ_{solved i} φ_i(x_r) φ_i(x_q) / D_i. The solved items' rows,
    // d_r u_r = g_r w_r, are then p linear equations in their p unknowns, solved at once:
    // sweeps from row to row converge at the rate of the coupling between the solved items
    // through the beam, which is not small (a mode's carrier item 1e-6 L from a clamped end,
    // the other item and mode 1 near its frequency), and a criterion of convergence relative
    // to the largest entry stops them before an entry of 1e-13 of it has a digit.
    m_index.clear();
    for (int r = 0; r < m; ++r)
        if (m_solve[r]) m_index.push_back(r);
    const Eigen::Index p = static_cast<Eigen::Index>(m_index.size());
    // (detail::inv: z̄/|z|², without the special cases of a complex division)
    for (int i = 0; i < n; ++i) m_inv_d[i] = m_solve[m + i] ? detail::inv(m_d[m + i]) : cd(0.0);
    if (p > 0) {
        m_A.resize(p, p);
        m_rhs.resize(p);
        for (Eigen::Index a = 0; a < p; ++a) {
            const int r = m_index[static_cast<std::size_t>(a)];
            cd kept = 0.0;  // the beam's kept modes under item r
            for (int i = 0; i < n; ++i)
                if (!m_solve[m + i]) kept += m_phi(r, i) * y[m + i];
            for (int q = 0; q < m; ++q) {
                cd H = 0.0;
                for (int i = 0; i < n; ++i) H += m_phi(r, i) * m_phi(q, i) * m_inv_d[i];
                m_H(a, q) = s2 * m_mass[q] * H;
            }
            m_rhs[a] = kept;
            for (int q = 0; q < m; ++q)
                if (!m_solve[q]) m_rhs[a] -= m_H(a, q) * y[q];
            m_rhs[a] *= m_g[r];
            for (Eigen::Index b = 0; b < p; ++b)
                m_A(a, b) = m_g[r] * m_H(a, m_index[static_cast<std::size_t>(b)]);
            m_A(a, a) += m_d[r];
        }
        if (p == 1) {
            y[m_index[0]] = m_rhs[0] / m_A(0, 0);
        } else {
            m_lu.compute(m_A);
            m_rhs = m_lu.solve(m_rhs);
            for (Eigen::Index a = 0; a < p; ++a) y[m_index[static_cast<std::size_t>(a)]] = m_rhs[a];
        }
    }
    // beam modes from the items: D_i U_i = −Σ_r φ_i(x_r) s² m_r u_r
    for (int r = 0; r < m; ++r) m_F[r] = s2 * m_mass[r] * y[r];
    for (int i = 0; i < n; ++i) {
        if (!m_solve[m + i]) continue;
        cd f = 0.0;
        for (int r = 0; r < m; ++r) f += m_phi(r, i) * m_F[r];
        y[m + i] = -f * m_inv_d[i];
    }
    double change = 0.0;
    bool finite = true;
    for (Eigen::Index k = 0; k < y.size(); ++k) {
        finite = finite && std::isfinite(y[k].real()) && std::isfinite(y[k].imag());
        change = std::max(change, std::norm(y[k] - m_dense[k]));
    }
    // a singular system of the solved items (another pole at s: a nearly double pair) or a
    // solution far off the dense one: the dense vector
    if (!finite || !(change <= kPolishAcceptance * kPolishAcceptance * top0)) {
        y = m_dense;
        return false;
    }
    return true;
}

cd ModePolish::polished_mode(cd& s, Eigen::Ref<Eigen::VectorXcd> y, const Eigen::VectorXcd& P,
                             cd dense_factor) {
    m_dense = y;
    const cd dense_pole = s;
    if (polish(s, y)) {
        // The pole by one Newton step on the Rayleigh functional yᵀQ(s)y = 0 (its derivative
        // is a = yᵀ(2sM̄ + C̄)y): the dense solve gives s only to about eps λ_max of the
        // undamped modes (9.5e-11 relative on an item's pole, with residues of a pair 0.25 %
        // apart then off by 1e-9), the step from a polished y to the round-off of s's own
        // terms. It is taken only where it moves s by at most kPolishAcceptance of |s|, as
        // the polish moves the entries; a nearly defective mode keeps the dense pole.
        beam_under_items(y);  // once for both forms at (s, y)
        const cd a0 = normalization(s, y);
        if (condition(s, y, a0) >= kModalConditionFloor) {
            const cd step = rayleigh(s, y) / a0;
            const bool real = s.imag() == 0.0;
            if (std::isfinite(step.real()) && std::isfinite(step.imag()) &&
                std::abs(step) <= kPolishAcceptance * std::abs(s) && step != 0.0) {
                const cd s1 = real ? cd((s - step).real(), 0.0) : s - step;
                y = m_dense;
                if (polish(s1, y)) {
                    s = s1;
                } else {
                    polish(s, y);  // the failed polish left y = m_dense: the first one again
                }
            }
        }
    }
    beam_under_items(y);
    const cd a = normalization(s, y);
    if (condition(s, y, a) >= kModalConditionFloor) return (y.transpose() * P)(0) / a;
    // nearly defective: the eigen-solution's own mode, pole and load factor, which belong
    // together
    y = m_dense;
    s = dense_pole;
    return dense_factor;
}

void ModePolish::beam_under_items(const Eigen::Ref<const Eigen::VectorXcd>& y) {
    const int m = m_m, n = m_n;
    for (int r = 0; r < m; ++r) {
        cd w = 0.0;
        for (int i = 0; i < n; ++i) w += m_phi(r, i) * y[m + i];
        m_w[r] = w;
    }
}

cd ModePolish::normalization(cd s, const Eigen::Ref<const Eigen::VectorXcd>& y) const {
    const int m = m_m, n = m_n;
    // 2 s yᵀ M̄ y + yᵀ C̄ y, C̄ = diag(0, 2 ζ_i Ω_i) + Σ_r c_r w_r w_rᵀ, w_rᵀ y = u_r − w_r
    cd mass = 0.0, damping = 0.0;
    for (int r = 0; r < m; ++r) {
        mass += m_mass[r] * y[r] * y[r];
        const cd stretch = y[r] - m_w[r];
        damping += m_c[r] * stretch * stretch;
    }
    for (int i = 0; i < n; ++i) {
        const cd U = y[m + i];
        mass += U * U;
        damping += 2.0 * m_zeta[i] * m_Omega[i] * U * U;
    }
    return 2.0 * s * mass + damping;
}

cd ModePolish::rayleigh(cd s, const Eigen::Ref<const Eigen::VectorXcd>& y) {
    const int m = m_m, n = m_n;
    const cd s2 = s * s;
    // yᵀQ(s)y row by row, Q(s) = s² M̄ + s C̄ + K̄ of Eq. 1.6: item r's row
    // (m_r s² + g_r) u_r − g_r w_r, beam mode i's D_i U_i − Σ_r φ_i(x_r) g_r (u_r − w_r)
    cd out = 0.0;
    for (int r = 0; r < m; ++r) {
        const cd g = m_c[r] * s + m_k[r];
        out += y[r] * ((m_mass[r] * s2 + g) * y[r] - g * m_w[r]);
        m_F[r] = g * (y[r] - m_w[r]);
    }
    for (int i = 0; i < n; ++i) {
        const double W = m_Omega[i], c = 2.0 * m_zeta[i] * W;
        cd f = 0.0;
        for (int r = 0; r < m; ++r) f += m_phi(r, i) * m_F[r];
        out += y[m + i] * ((s2 + c * s + W * W) * y[m + i] - f);
    }
    return out;
}

double ModePolish::condition(cd s, const Eigen::Ref<const Eigen::VectorXcd>& y, cd a) const {
    double weighted = 0.0;
    for (int r = 0; r < m_m; ++r) weighted += m_mass[r] * std::norm(y[r]);
    for (int i = 0; i < m_n; ++i) weighted += std::norm(y[m_m + i]);
    const double denominator = 2.0 * std::abs(s) * weighted;
    return denominator > 0.0 ? std::abs(a) / denominator : 0.0;
}

}  // namespace beamequip::detail
