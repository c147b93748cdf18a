#include "beamequip/green.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "beamequip/poles.hpp"
#include "beamequip/validate.hpp"
#include "characteristic.hpp"  // mul, inv
#include "green_detail.hpp"
#include "per_thread.hpp"
#include "perturbation_detail.hpp"

namespace beamequip {

namespace {

using cd = std::complex<double>;

std::string idx(const char* name, int k) { return std::string(name) + "[" + std::to_string(k) + "]"; }

// Pole and residue factor of h_{w,xi}(t) = e^{-xi w t} sin(w_d t)/w_d = 2 Re[fac e^{s t}].
void sdof_pole(double w, double xi, cd& s, cd& fac) {
    const double wd = w * std::sqrt(1.0 - xi * xi);
    s = cd(-xi * w, wd);
    fac = 1.0 / cd(0.0, 2.0 * wd);
}

// A first-order coefficient num/den; 0 when there is no coupling (num == 0), and an error for
// a coupled exact resonance, which only a tuned pair can represent.
double ratio(double num, double den, int item, int mode) {
    if (num == 0.0) return 0.0;
    if (den == 0.0) {
        throw InvalidArgument("pairs",
                              "to contain every resonant (item, mode) pair (" + item_name(item) +
                                  " and beam mode " + std::to_string(mode) +
                                  " have equal frequencies)",
                              "no such pair", std::nullopt, item);
    }
    return num / den;
}

void check_pair(const TunedPair& p, int k, int m, int n) {
    // the common case first, without forming the names of the messages
    if (p.item >= 0 && p.item < m && p.mode >= 1 && p.mode <= n && std::isfinite(p.Omega) &&
        p.Omega > 0.0 && std::isfinite(p.alpha) && std::isfinite(p.gamma) && p.gamma > 0.0 &&
        std::isfinite(p.zeta)) {
        return;
    }
    const std::string base = idx("pairs", k);
    if (p.item < 0 || p.item >= m) {
        fail(base + ".item", "in [0, " + std::to_string(m) + ")", static_cast<double>(p.item));
    }
    if (p.mode < 1 || p.mode > n) {
        fail(base + ".mode", "in [1, " + std::to_string(n) + "]", static_cast<double>(p.mode));
    }
    require_positive(base + ".Omega", p.Omega);
    require_finite(base + ".alpha", p.alpha);
    require_positive(base + ".gamma", p.gamma);
    require_finite(base + ".zeta", p.zeta);
}

// 1/(k + 2) and 1/(k + 3), k = 0..20: phi12's Horner sums multiply by them where they divided
// (a division's latency is several multiplications', and each step waits for the last).
struct HornerReciprocals {
    double r2[21]{}, r3[21]{};
    constexpr HornerReciprocals() {
        for (int k = 0; k < 21; ++k) {
            r2[k] = 1.0 / (k + 2);
            r3[k] = 1.0 / (k + 3);
        }
    }
};
constexpr HornerReciprocals kHorner{};

}  // namespace

void phi12(cd z, cd& ez, cd& p1, cd& p2) {
    ez = std::exp(z);
    if (std::norm(z) < 1.0) {  // |z| < 1
        // Horner on sum z^k/(k+1)! and sum z^k/(k+2)!, 21 terms: remainder < 1/22! ~ 1e-21.
        cd t1 = 0.0, t2 = 0.0;
        for (int k = 20; k >= 0; --k) {
            t1 = detail::mul(t1, z) * kHorner.r2[k] + 1.0;
            t2 = detail::mul(t2, z) * kHorner.r3[k] + 1.0;
        }
        p1 = t1;
        p2 = 0.5 * t2;
    } else {
        // no cancellation for |z| >= 1; 1/z once (z != 0 here), its products in place of two
        // complex divisions
        const cd iz = detail::inv(z);
        p1 = detail::mul(ez - 1.0, iz);
        p2 = detail::mul(ez - 1.0 - z, detail::mul(iz, iz));
    }
}

namespace {

// The inputs both first-order models need: the load on the beam, every mode under-damped.
void check_closed_form(const System& system, const Point& x_p) {
    system.structure().check_point("load.x", x_p);
    const Eigen::VectorXd& zeta = system.damping_ratios();
    for (int i = 0; i < system.n_modes(); ++i) {
        if (zeta[i] >= 1.0) {
            fail(system.damping_parameter(i), "< 1 for the closed form (under-damped)", zeta[i]);
        }
    }
    for (int r = 0; r < system.n_equipment(); ++r) {
        const double xi = system.equipment()[static_cast<std::size_t>(r)].damping_ratio();
        if (xi >= 1.0) {
            fail_item(r, item_name(r) + ".damping_ratio", "< 1 for the closed form (under-damped)",
                      xi);
        }
    }
}

// The buffers of green_core.
struct GreenBuffers {
    Eigen::VectorXd phi_p, lam, comp, beam_comp;
    Eigen::MatrixXd phi_r, item, Wrm, rows;
    std::vector<int> pair_of_mode;
};

// The buffers of closed_form_model: the perturbation's structure and green_core's.
struct ClosedFormBuffers {
    ModalResult structure;
    GreenBuffers buf;
};

// green_model into `out` (every member written, in its own storage); with want_coefficients
// false the poles and coefficients are left empty (the SRSS terms, pair_of_item and the
// tuned-pair models are the same, as are the checks).
void green_core(const System& system, const Point& x_p, const std::vector<TunedPair>& pairs,
                bool want_coefficients, GreenBuffers& buf, GreenModel& out) {
    const Structure& st = system.structure();
    check_closed_form(system, x_p);
    const int m = system.n_equipment(), n = system.n_modes(), N = m + n;
    const Eigen::VectorXd& zeta = system.damping_ratios();  // per mode
    const Eigen::VectorXd& Om = system.beam_frequencies();
    Eigen::VectorXd& phi_p = buf.phi_p;
    st.mode_shapes_into(n, x_p, phi_p);
    Eigen::MatrixXd& phi_r = buf.phi_r;
    phi_r = system.mode_shapes_at_items();
    for (int i = 0; i < n; ++i) {
        if (st.is_node_value(i + 1, phi_p[i])) phi_p[i] = 0.0;
        for (int r = 0; r < m; ++r) {
            if (st.is_node_value(i + 1, phi_r(r, i))) phi_r(r, i) = 0.0;
        }
    }
    // per item: sqrt(m_r), omega_r, xi_r, then omega_r^2 and the zeroth-order eigenvalue
    Eigen::MatrixXd& item = buf.item;
    item.resize(m, 3);
    auto sq = item.col(0), w = item.col(1), xi = item.col(2);
    for (int r = 0; r < m; ++r) {
        const Equipment& e = system.equipment()[r];
        sq[r] = std::sqrt(e.mass());
        w[r] = e.frequency();
        xi[r] = e.damping_ratio();
    }
    // W_{r, m+i} = -omega_r^2 g_ri, g_ri = sqrt(m_r) phi_i(x_r) (Eq. 1.12)
    Eigen::MatrixXd& Wrm = buf.Wrm;
    Wrm.resize(m, n);
    for (int r = 0; r < m; ++r) {
        for (int i = 0; i < n; ++i) Wrm(r, i) = -(w[r] * w[r]) * (sq[r] * phi_r(r, i));
    }

    out.paper = true;
    out.pairs = pairs;
    out.pair_of_item.assign(m, -1);
    std::vector<int>& pair_of_mode = buf.pair_of_mode;
    pair_of_mode.assign(n, -1);
    for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
        const TunedPair& p = pairs[k];
        check_pair(p, k, m, n);
        if (out.pair_of_item[p.item] >= 0 || pair_of_mode[p.mode - 1] >= 0) {
            fail("pairs",
                 "disjoint for the paper's model (one item per beam mode and one mode per item; "
                 "closed_form_model covers every cluster)",
                 item_name(p.item) + " / beam mode " + std::to_string(p.mode) +
                     " in more than one pair");
        }
        out.pair_of_item[p.item] = k;
        pair_of_mode[p.mode - 1] = k;
    }
    // zeroth-order eigenvalues; a unit vector of a pair has the degenerate value Omega^2
    Eigen::VectorXd& lam = buf.lam;
    lam.resize(N);
    auto lam_item = lam.head(m), lam_mode = lam.tail(n);
    lam_item = w.cwiseProduct(w);
    lam_mode = Om.cwiseProduct(Om);
    for (const TunedPair& p : pairs) {
        lam_item[p.item] = p.Omega * p.Omega;
        lam_mode[p.mode - 1] = p.Omega * p.Omega;
    }

    // the poles in their order: detuned items, detuned beam modes with phi_l(x_p) != 0, then
    // two per pair; the coefficients are written straight into their column
    const int n_pairs = static_cast<int>(pairs.size());
    Eigen::Index nP = 2 * n_pairs;
    for (int r = 0; r < m; ++r) nP += out.pair_of_item[r] < 0;
    for (int i = 0; i < n; ++i) nP += pair_of_mode[i] < 0 && phi_p[i] != 0.0;
    if (want_coefficients) {
        out.poles.resize(nP);
        out.coefficients.setZero(N, nP);
    } else {
        out.poles.resize(0);
        out.coefficients.resize(0, 0);
    }
    Eigen::Index col = 0;
    out.srss.resize(m);
    for (auto& v : out.srss) {
        v.clear();
        v.reserve(static_cast<std::size_t>(n + 2 + 2 * n_pairs));
    }

    // --- detuned equipment modes (Eqs. 2.1.3-2.1.5, 2.2.1-2.2.2): the beam modes' first-order
    // components all feed ONE modal load D_r (the SRSS of Eq. 4.1.1 must square the sum)
    Eigen::VectorXd& comp = buf.comp;  // beam rows of psi_r: W_{m+i,r}/(omega_r^2 - lambda0_i)
    comp.resize(n);
    for (int r = 0; r < m; ++r) {
        if (out.pair_of_item[r] >= 0) continue;
        double D = 0.0;
        for (int i = 0; i < n; ++i) {
            comp[i] = ratio(Wrm(r, i), w[r] * w[r] - lam_mode[i], r, i + 1);
            D += comp[i] * phi_p[i];
        }
        if (want_coefficients) {
            cd s, fac;
            sdof_pole(w[r], xi[r], s, fac);
            auto c = out.coefficients.col(col);
            c[r] = D / sq[r] * fac;
            for (int i = 0; i < n; ++i) c[m + i] = comp[i] * D * fac;
            out.poles[col] = s;
        }
        ++col;
        out.srss[r].push_back({D / sq[r], w[r], xi[r]});
    }

    // --- detuned beam modes (Eq. 2.2.3); equipment rows m_r^{-1/2} W_{r,m+i}/(Omega_i^2 - lambda0_r)
    for (int i = 0; i < n; ++i) {
        if (pair_of_mode[i] >= 0 || phi_p[i] == 0.0) continue;
        cd s, fac;
        if (want_coefficients) sdof_pole(Om[i], zeta[i], s, fac);
        for (int r = 0; r < m; ++r) {
            const double row = ratio(Wrm(r, i), Om[i] * Om[i] - lam_item[r], r, i + 1) / sq[r];
            if (want_coefficients) out.coefficients(r, col) = row * phi_p[i] * fac;
            out.srss[r].push_back({row * phi_p[i], Om[i], zeta[i]});
        }
        if (want_coefficients) {
            out.coefficients(m + i, col) = phi_p[i] * fac;
            out.poles[col] = s;
        }
        ++col;
    }

    // --- tuned pairs (Eqs. 3.2.3-3.2.9 by residues)
    Eigen::VectorXd& beam_comp = buf.beam_comp;
    beam_comp.resize(n);
    Eigen::MatrixXd& rows = buf.rows;
    rows.resize(N, 2);
    out.tuned.clear();
    out.tuned.reserve(pairs.size());
    for (const TunedPair& p : pairs) {
        const int k = p.item, l = p.mode - 1;
        const double z = p.zeta, R = std::sqrt(p.alpha * p.alpha + p.gamma), Omg = p.Omega;
        const double Nn = 1.0 + z * z, Om2 = Omg * Omg;
        // first-order components of v_+ = e_k - zeta e_{m+l}, v_- = zeta e_k + e_{m+l}
        // toward the outside unit vectors: beam modes i != l couple through W_{m+i,k}
        beam_comp.setZero();
        double corr = 0.0;  // S of a_+ = -zeta phi_l + S, a_- = phi_l + zeta S
        for (int i = 0; i < n; ++i) {
            if (i == l) continue;
            beam_comp[i] = ratio(Wrm(k, i), Om2 - lam_mode[i], k, i + 1);
            corr += beam_comp[i] * phi_p[i];
        }
        const double a[2] = {-z * phi_p[l] + corr, phi_p[l] + z * corr};
        // real-space rows (N x 2) of (psi_+, psi_-)
        rows.setZero();
        rows(k, 0) = 1.0 / sq[k];
        rows(k, 1) = z / sq[k];
        for (int r = 0; r < m; ++r) {
            if (r == k) continue;
            // e_r^T W v_+ = W_{r,m+l}(-zeta), e_r^T W v_- = W_{r,m+l}
            const double f = ratio(Wrm(r, l), Om2 - lam_item[r], r, l + 1) / sq[r];
            rows(r, 0) = -z * f;
            rows(r, 1) = f;
        }
        rows(m + l, 0) = -z;
        rows(m + l, 1) = 1.0;
        for (int i = 0; i < n; ++i) {
            if (i == l) continue;
            rows(m + i, 0) = beam_comp[i];
            rows(m + i, 1) = z * beam_comp[i];
        }
        // 2x2 damping (Eq. 3.2.4 plus the beam damping of mode l): G = diag(R, -R) + i c/(N Omega)
        const double ce = 2.0 * xi[k] * Omg, cb = 2.0 * zeta[l] * Omg;
        const double c00 = ce + cb * z * z, c01 = ce * z - cb * z, c11 = ce * z * z + cb;
        const double sc = 1.0 / (Nn * Omg);
        const cd G00(R, c00 * sc), G01(0.0, c01 * sc), G11(-R, c11 * sc);
        const cd tr = G00 + G11, det = G00 * G11 - G01 * G01;
        cd disc = std::sqrt(tr * tr / 4.0 - det);
        const double split = 1e-6 * std::max(R, 1e-300);
        if (std::abs(disc) < split) disc = split;  // double root: split symmetrically (O(1e-12))
        const cd wr[2] = {-tr / 2.0 + disc, -tr / 2.0 - disc};
        cd sp[2];
        for (int j = 0; j < 2; ++j) {
            const cd wj = wr[j], wo = wr[1 - j];
            sp[j] = cd(0.0, Omg) - cd(0.0, Omg) * wj / 2.0;
            if (want_coefficients) {
                // adj(Q(w_j)), Q = w I + G
                const cd q00 = wj + G00, q11 = wj + G11;
                const cd den = cd(0.0, 2.0) * Nn * Omg * (wj - wo);
                const cd r0 = (q11 * a[0] - G01 * a[1]) / den;  // (adj Q a)/den, row +
                const cd r1 = (-G01 * a[0] + q00 * a[1]) / den;  // row -
                out.poles[col] = sp[j];
                out.coefficients.col(col) =
                    rows.col(0).cast<cd>() * r0 + rows.col(1).cast<cd>() * r1;
            }
            ++col;
        }
        TunedPairModel tm;
        tm.pair = p;
        tm.theta = std::abs(disc.real());
        tm.rho = std::abs(disc.imag());
        tm.xi = (tr / 2.0).imag();  // = xi_k + zeta_l: envelope e^{-xi_m Omega t / 2}
        tm.amplitude = std::abs(phi_p[l] * phi_r(k, l));
        out.tuned.push_back(tm);
        // non-dominant part of u_k from the pair: the load S (1, zeta) drives
        // m_k^{-1/2}(h_+ + zeta^2 h_-)/N S ~ m_k^{-1/2} S h_Omega
        out.srss[k].push_back({corr / sq[k], Omg, 0.5 * tm.xi});
        // the pair's two modes as uncoupled oscillators for the SRSS of the other items
        for (int j = 0; j < 2; ++j) {
            const double wj = std::abs(sp[j]), xj = -sp[j].real() / wj;
            for (int r = 0; r < m; ++r) {
                if (r != k) out.srss[r].push_back({rows(r, j) * a[j] / Nn, wj, xj});
            }
        }
    }
}

GreenModel green_core(const System& system, const Point& x_p, const std::vector<TunedPair>& pairs,
                      bool want_coefficients) {
    GreenBuffers buf;
    GreenModel out;
    green_core(system, x_p, pairs, want_coefficients, buf, out);
    return out;
}

}  // namespace

GreenModel green_model(const System& system, const Point& x_p,
                       const std::vector<TunedPair>& pairs) {
    return green_core(system, x_p, pairs, true);
}

GreenModel green_model_terms(const System& system, const Point& x_p,
                             const std::vector<TunedPair>& pairs) {
    return green_core(system, x_p, pairs, false);
}

bool paper_model_applies(const std::vector<Cluster>& clusters) {
    for (const Cluster& c : clusters) {
        if (c.items.size() != 1 || c.modes.size() != 1) return false;
    }
    return true;
}

GreenModel closed_form_model(const System& system, const Point& x_p, double tuning_threshold,
                             bool want_coefficients) {
    GreenModel out;
    detail::closed_form_model(system, x_p, tuning_threshold, want_coefficients, out);
    return out;
}

void detail::closed_form_model(const System& system, const Point& x_p, double tuning_threshold,
                               bool want_coefficients, GreenModel& out) {
    // kept per thread, so that a repeated model of the paper's kind allocates nothing
    ClosedFormBuffers& kept = detail::per_thread<ClosedFormBuffers>();
    ModalResult& structure = kept.structure;
    GreenBuffers& buf = kept.buf;
    detail::perturbation_structure(system, tuning_threshold, structure);
    if (paper_model_applies(structure.clusters)) {
        green_core(system, x_p, structure.tuned_pairs, want_coefficients, buf, out);
        return;
    }
    // The general first-order model: the perturbation modes of every cluster as damped
    // Rayleigh-Ritz groups (poles.hpp), each pole a term of the modal sum and, for the
    // estimate, an oscillator of the SRSS with the coefficient 2 omega_d |R_rj|.
    check_closed_form(system, x_p);
    const PoleModel pm = first_order_pole_model(system, x_p, tuning_threshold, want_coefficients);
    const int m = system.n_equipment();
    out = GreenModel{};
    out.paper = false;
    out.pair_of_item.assign(static_cast<std::size_t>(m), -1);
    out.srss.resize(static_cast<std::size_t>(m));
    for (Eigen::Index j = 0; j < pm.size(); ++j) {
        const double wd = pm.poles[j].imag();
        if (!(wd > 0.0)) continue;  // a real pole has no oscillator of the spectrum
        for (int r = 0; r < m; ++r) {
            out.srss[static_cast<std::size_t>(r)].push_back(
                {2.0 * wd * std::abs(pm.residues(r, j)), pm.frequency(j), pm.damping_ratio(j)});
        }
    }
    if (want_coefficients) {
        // Y = sum_j w_j Re[R_j q_j] = sum_j 2 Re[(w_j / 2) R_j q_j]
        out.poles = pm.poles;
        out.coefficients = pm.all_residues * (0.5 * pm.weights).asDiagonal();
    }
}

TimeHistory closed_form_response(const System& system, const ImpactLoad& load,
                                 const Eigen::VectorXd& t, double tuning_threshold) {
    for (Eigen::Index k = 0; k < t.size(); ++k) {
        const std::string name = idx("t", static_cast<int>(k));
        require_finite(name, t[k]);
        if (t[k] < 0.0) fail(name, ">= 0", t[k]);
    }
    const GreenModel g = closed_form_model(system, load.x(), tuning_threshold, true);
    const Eigen::Index nt = t.size(), nP = g.poles.size();
    TimeHistory h(system, nt, "closed_form");
    h.t = t;
    h.displacement.setZero();
    h.velocity.setZero();
    h.acceleration.setZero();
    h.envelope = Eigen::MatrixXd::Zero(nt, system.n_dof());
    if (nP == 0 || nt == 0) return h;

    // q_j at every knot by the exact recurrence over the linear pieces:
    // q(a + h) = e^{s h} q(a) + p0 h phi_1(s h) + slope h^2 phi_2(s h)
    const Eigen::VectorXd& tk = load.times();
    const Eigen::VectorXd& pk = load.values();
    const Eigen::Index nk = tk.size();
    Eigen::MatrixXcd qk(nP, nk);
    qk.col(0).setZero();
    for (Eigen::Index k = 0; k + 1 < nk; ++k) {
        const double hk = tk[k + 1] - tk[k], p0 = pk[k], sl = (pk[k + 1] - pk[k]) / hk;
        for (Eigen::Index j = 0; j < nP; ++j) {
            const cd z = g.poles[j] * hk;
            cd ez, p1, p2;
            phi12(z, ez, p1, p2);
            qk(j, k + 1) = ez * qk(j, k) + p0 * hk * p1 + sl * hk * hk * p2;
        }
    }
    // q_j at the output times: zero up to the first knot, the piece's formula inside, the free
    // decay e^{s (t - t_last)} q(t_last) after the last knot
    Eigen::MatrixXcd Q(nP, nt);
    Eigen::VectorXd p_right(nt);  // p(t+), 0 at and after t_last
    const double* kb = tk.data();
    const double* ke = kb + nk;
    const double t_last = tk[nk - 1];
    for (Eigen::Index i = 0; i < nt; ++i) {
        const double ti = t[i];
        p_right[i] = ti >= t_last ? 0.0 : load.evaluate(ti);
        if (ti <= tk[0]) {
            Q.col(i).setZero();
        } else if (ti > t_last) {
            const double tau = ti - t_last;
            for (Eigen::Index j = 0; j < nP; ++j) Q(j, i) = std::exp(g.poles[j] * tau) * qk(j, nk - 1);
        } else {
            // the piece [t_k, t_{k+1}] with t_k < ti <= t_{k+1}
            const Eigen::Index k1 = std::lower_bound(kb, ke, ti) - kb;
            const Eigen::Index k = k1 - 1;
            const double tau = ti - tk[k], p0 = pk[k], sl = (pk[k1] - pk[k]) / (tk[k1] - tk[k]);
            for (Eigen::Index j = 0; j < nP; ++j) {
                const cd z = g.poles[j] * tau;
                cd ez, p1, p2;
                phi12(z, ez, p1, p2);
                Q(j, i) = ez * qk(j, k) + p0 * tau * p1 + sl * tau * tau * p2;
            }
        }
    }
    const Eigen::MatrixXcd CT = g.coefficients.transpose();  // (nP, N)
    const Eigen::MatrixXcd Z = Q.transpose() * CT;  // Y = 2 Re Z: its envelope is 2 |Z|
    h.displacement = 2.0 * Z.real();
    h.envelope = 2.0 * Z.cwiseAbs();
    // Y' = sum 2 Re[c s q] (+ p sum 2 Re c = 0: every Green's function starts at 0)
    Q.array().colwise() *= g.poles.array();
    h.velocity = 2.0 * (Q.transpose() * CT).real();
    // Y'' = sum 2 Re[c s^2 q] + p(t+) sum 2 Re[c s]
    Q.array().colwise() *= g.poles.array();
    const Eigen::VectorXd jump = 2.0 * (g.coefficients * g.poles).real();
    h.acceleration = 2.0 * (Q.transpose() * CT).real() + p_right * jump.transpose();
    return h;
}

}  // namespace beamequip
