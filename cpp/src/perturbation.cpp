// First-order matrix-perturbation modal properties (§2.1, §3.1, clusters).
//
// A line-by-line port of python/beamequip/reference/perturbation.py; the comments name the
// reference function each piece comes from. docs/derivation.md (Part II) has the derivation.
#include "beamequip/perturbation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamequip/validate.hpp"

namespace beamequip {

namespace {

// |sin(i pi x / L)| at or below this counts as a node: no coupling (the rule of
// Equipment::tuned, docs/api.md).
constexpr double kNodeTol = 1e-8;

// ------------------------------------------------------------------ union-find (_find, _union)
int find_root(std::vector<int>& parent, int a) {
    while (parent[a] != a) {
        parent[a] = parent[parent[a]];
        a = parent[a];
    }
    return a;
}

// The root of a set is always its smallest state.
void unite(std::vector<int>& parent, int a, int b) {
    const int ra = find_root(parent, a);
    const int rb = find_root(parent, b);
    if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
}

// The groups of a union-find forest, each ascending, ordered by their smallest member
// (the reference's sorted(roots.values()) / dict in insertion order).
std::vector<std::vector<int>> groups_of(std::vector<int>& parent) {
    const int N = static_cast<int>(parent.size());
    std::vector<int> slot(N, -1);
    std::vector<std::vector<int>> out;
    for (int p = 0; p < N; ++p) {
        const int r = find_root(parent, p);
        if (slot[r] < 0) {
            slot[r] = static_cast<int>(out.size());
            out.emplace_back();
        }
        out[slot[r]].push_back(p);
    }
    return out;
}

// van Vleck second-order term wa wb (1/da + 1/db)/2 (_vv). 0 when a numerator is 0 (no
// coupling), and when a gap is exactly 0: that outside state is resonant with the cluster,
// and the merge guard of perturbation_modes takes it in before the result is used.
double van_vleck(double wa, double wb, double da, double db) {
    if (wa == 0.0 || wb == 0.0 || da == 0.0 || db == 0.0) return 0.0;
    return 0.5 * wa * wb * (1.0 / da + 1.0 / db);
}

// "[0, 1]": a list of ints as Python prints it.
std::string int_list(const std::vector<int>& v) {
    std::string s = "[";
    for (std::size_t j = 0; j < v.size(); ++j) s += (j ? ", " : "") + std::to_string(v[j]);
    return s + "]";
}

// Plain inputs of the numerical core (the reference's _coupling).
struct Coupling {
    Eigen::VectorXd masses;  // m_r [mass]
    Eigen::VectorXd omegas;  // omega_r = sqrt(k_r/m_r) [rad/s]
    Eigen::VectorXd Omegas;  // Omega_i [rad/s], ascending
    Eigen::MatrixXd g;       // signed g_ri = sqrt(m_r) phi_i(x_r) (m, n); exact 0 at nodes
};

Coupling coupling(const System& system) {
    const Beam& beam = system.beam();
    const auto& items = system.equipment();
    const int n = system.n_modes();
    const int m = static_cast<int>(items.size());
    Coupling c;
    c.masses.resize(m);
    c.omegas.resize(m);
    for (int r = 0; r < m; ++r) {
        c.masses[r] = items[r].mass();
        c.omegas[r] = std::sqrt(items[r].stiffness() / items[r].mass());
    }
    c.Omegas = system.beam_frequencies();
    const double amp = std::sqrt(2.0 / (beam.rhoA() * beam.L()));
    const Eigen::MatrixXd& phi = system.mode_shapes_at_items();  // phi_i(x_r)
    c.g = Eigen::MatrixXd::Zero(m, n);
    for (int r = 0; r < m; ++r) {
        for (int i = 0; i < n; ++i) {
            if (std::abs(phi(r, i)) <= kNodeTol * amp) continue;  // a node
            c.g(r, i) = std::sqrt(items[r].mass()) * phi(r, i);
        }
    }
    return c;
}

// Throw if an item is tuned (rule (a)) to a beam mode above n_modes (_check_truncation).
// Such an item is not coupled to that mode in the truncated model, so the tuned splitting
// would be lost without a warning; the remedy is a larger n_modes.
void check_truncation(const System& system, const Eigen::VectorXd& omegas, double tau) {
    const Beam& beam = system.beam();
    const int n = system.n_modes();
    const auto& items = system.equipment();
    if (items.empty()) return;
    const double W1 = beam.frequency(1);
    const double amp = std::sqrt(2.0 / (beam.rhoA() * beam.L()));
    for (std::size_t r = 0; r < items.size(); ++r) {
        const Equipment& e = items[r];
        // Omega_i = i^2 Omega_1: the modes nearest to omega_r are around sqrt(omega_r/Omega_1)
        const double c = std::sqrt(omegas[static_cast<Eigen::Index>(r)] / W1);
        struct Found {
            int mode;
            double alpha, gamma;
        };
        std::vector<Found> found;
        const int lo = std::max(n + 1, static_cast<int>(std::floor(c)) - 1);
        const int hi = static_cast<int>(std::ceil(c)) + 2;  // exclusive
        for (int i = lo; i < hi; ++i) {
            const double phi = beam.mode_shape(i, e.x());
            if (std::abs(phi) <= kNodeTol * amp) continue;
            const double Wi = W1 * i * i;
            const double w = omegas[static_cast<Eigen::Index>(r)];
            const double alpha = (w - Wi) / (0.5 * (w + Wi));
            const double gri = std::sqrt(e.mass()) * phi;
            if (std::abs(alpha) <= std::min(tau * std::abs(gri), kAlphaMax)) {  // rule (a)
                found.push_back({i, alpha, gri * gri});
            }
        }
        if (!found.empty()) {
            std::size_t best = 0;  // smallest |alpha|, the first one on ties
            int need = found[0].mode;
            std::vector<int> modes;
            for (std::size_t j = 0; j < found.size(); ++j) {
                if (std::abs(found[j].alpha) < std::abs(found[best].alpha)) best = j;
                need = std::max(need, found[j].mode);
                modes.push_back(found[j].mode);
            }
            throw std::invalid_argument(
                "n_modes must be >= " + std::to_string(need) + " to include beam mode(s) " +
                int_list(modes) + ", to which equipment[" + std::to_string(r) +
                "] is tuned (mode " + std::to_string(found[best].mode) +
                ": alpha = " + format_value(found[best].alpha) +
                ", gamma = " + format_value(found[best].gamma) + "), got " + std::to_string(n));
        }
    }
}

// A cluster eigenvalue <= 0: the coupling is too large for the method (_check_positive).
// The first-order block drops the O(gamma) terms that keep E (Eq. 1.9) positive definite; a
// pair's block [[w^2, -w Om g], [-w Om g, W_l^2]] stays positive definite only while
// Om^2 g^2 < W_l^2 (tuned: gamma < 1).
void check_positive(const Eigen::VectorXd& mu, const std::vector<int>& Pa, int m,
                    const Eigen::MatrixXd& g) {
    if ((mu.array() > 0.0).all()) return;
    std::vector<int> items, modes;
    for (int p : Pa) {
        if (p < m) {
            items.push_back(p);
        } else {
            modes.push_back(p - m + 1);
        }
    }
    double gam = 0.0;
    for (int r : items) {
        for (int i : modes) gam = std::max(gam, g(r, i - 1) * g(r, i - 1));
    }
    throw std::invalid_argument(
        "gamma must be small for method='perturbation' (the first-order block of equipment " +
        int_list(items) + " and beam modes " + int_list(modes) + " has the eigenvalue " +
        format_value(mu.minCoeff()) + " <= 0; use method='exact'), got " + format_value(gam));
}

// Symmetric eigen-decomposition, eigenvalues ascending (numpy.linalg.eigh).
void eigh(const Eigen::MatrixXd& A, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(A);
    if (solver.info() != Eigen::Success) {
        throw std::runtime_error(
            "perturbation_modes: the symmetric eigen-solver of a cluster block did not converge");
    }
    values = solver.eigenvalues();
    vectors = solver.eigenvectors();
}

// Eigenpairs of one cluster (_solve_cluster): its first-order block, split at second order
// where needed. mu (k) and unit eigenvectors C (k, k) in the cluster's states Pa; Q are the
// states outside. A single state gives (lam0_p, [1]) (Eqs. 2.1.1-2.1.2). Block eigenvalues
// that first order leaves degenerate on the scale of the second-order coupling S
// (|mu_a - mu_b| <= 2 tau |S_ab|) are grouped, and each group is re-diagonalized with
// diag(mu) + S (degenerate perturbation theory at the next order).
void solve_cluster(const std::vector<int>& Pa, const std::vector<int>& Q,
                   const Eigen::VectorXd& lam0, const Eigen::MatrixXd& W,
                   const Eigen::MatrixXd& V, double tau, int m, const Eigen::MatrixXd& g,
                   Eigen::VectorXd& mu, Eigen::MatrixXd& C) {
    const int k = static_cast<int>(Pa.size());
    if (k == 1) {
        mu = Eigen::VectorXd::Constant(1, lam0[Pa[0]]);
        C = Eigen::MatrixXd::Ones(1, 1);
        return;
    }
    // First-order block: H_P plus the item-beam couplings -omega_r Omega_ri g_ri,
    // Omega_ri = (omega_r + Omega_i)/2 (the pair's Omega of §3.1). The exact reduction of
    // Eq. 1.7 couples with omega_r lambda^{1/2} g_ri and has no O(gamma) diagonal term; W's
    // -omega_r^2 g_ri is the same to first order (docs/derivation.md (Part II) §3).
    Eigen::VectorXd sq(k);
    for (int a = 0; a < k; ++a) sq[a] = std::sqrt(lam0[Pa[a]]);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(k, k);
    for (int a = 0; a < k; ++a) B(a, a) = lam0[Pa[a]];
    for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) {
            if ((Pa[a] < m && m <= Pa[b]) || (Pa[b] < m && m <= Pa[a])) {
                const double w_item = Pa[a] < m ? sq[a] : sq[b];
                B(a, b) = W(Pa[a], Pa[b]) * 0.5 * (sq[a] + sq[b]) / w_item;
            }
        }
    }
    eigh(B, mu, C);
    check_positive(mu, Pa, m, g);
    // second-order operator between block eigenvectors (van Vleck form)
    const int nq = static_cast<int>(Q.size());
    Eigen::MatrixXd WP(nq, k);  // W[Q, Pa]
    for (int qi = 0; qi < nq; ++qi) {
        for (int b = 0; b < k; ++b) WP(qi, b) = W(Q[qi], Pa[b]);
    }
    const Eigen::MatrixXd WQ = WP * C;  // (|Q|, k): coupling of outside state q to vector a
    Eigen::MatrixXd VP(k, k);           // V[Pa, Pa]
    for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) VP(a, b) = V(Pa[a], Pa[b]);
    }
    Eigen::MatrixXd S = C.transpose() * VP * C;
    // S_ab += sum_q van_vleck(WQ_qa, WQ_qb, mu_a - lam0_q, mu_b - lam0_q), with the k |Q|
    // reciprocals 1/(mu_a - lam0_q) formed once: the same operations as van_vleck()
    Eigen::MatrixXd D(nq, k), Dinv(nq, k);
    for (int a = 0; a < k; ++a) {
        for (int qi = 0; qi < nq; ++qi) {
            D(qi, a) = mu[a] - lam0[Q[qi]];
            Dinv(qi, a) = D(qi, a) != 0.0 ? 1.0 / D(qi, a) : 0.0;
        }
    }
    for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) {
            for (int qi = 0; qi < nq; ++qi) {
                const double wa = WQ(qi, a), wb = WQ(qi, b);
                if (wa == 0.0 || wb == 0.0 || D(qi, a) == 0.0 || D(qi, b) == 0.0) continue;
                S(a, b) += 0.5 * wa * wb * (Dinv(qi, a) + Dinv(qi, b));
            }
        }
    }
    S = (0.5 * (S + S.transpose())).eval();
    std::vector<int> parent(k);
    std::iota(parent.begin(), parent.end(), 0);
    for (int a = 0; a < k; ++a) {
        for (int b = a + 1; b < k; ++b) {
            // Degenerate on the scale of the second-order coupling, or exactly degenerate (the
            // eigen-solver's basis of an exactly degenerate pair may happen to diagonalize S,
            // S_ab = 0, and the pair must still get its second-order split: without this the
            // result depended on the order in which identical items were listed).
            const double gap = std::abs(mu[a] - mu[b]);
            const bool degenerate = gap <= 1e-12 * std::max(std::abs(mu[a]), std::abs(mu[b]));
            if ((S(a, b) != 0.0 && gap <= 2.0 * tau * std::abs(S(a, b))) || degenerate) {
                unite(parent, a, b);
            }
        }
    }
    for (const std::vector<int>& G : groups_of(parent)) {
        const int kg = static_cast<int>(G.size());
        if (kg < 2) continue;
        Eigen::MatrixXd A(kg, kg);  // diag(mu[G]) + S[G, G]
        Eigen::MatrixXd CG(k, kg);  // C[:, G]
        for (int a = 0; a < kg; ++a) {
            for (int b = 0; b < kg; ++b) A(a, b) = S(G[a], G[b]) + (a == b ? mu[G[a]] : 0.0);
            CG.col(a) = C.col(G[a]);
        }
        Eigen::VectorXd nu;
        Eigen::MatrixXd R;
        eigh(A, nu, R);
        const Eigen::MatrixXd CR = CG * R;
        for (int a = 0; a < kg; ++a) {
            C.col(G[a]) = CR.col(a);
            mu[G[a]] = nu[a];
        }
    }
    check_positive(mu, Pa, m, g);
}

}  // namespace

TunedPair tuned_pair(int item, int mode, double omega, double Omega_l, double g) {
    require_positive("omega", omega);
    require_positive("Omega_l", Omega_l);
    require_finite("g", g);
    if (g == 0.0) {
        fail("g",
             "nonzero (equipment[" + std::to_string(item) + "] at a node of beam mode " +
                 std::to_string(mode) + " has gamma = 0 and zeta undefined)",
             g);
    }
    TunedPair p;
    p.item = item;
    p.mode = mode;
    p.Omega = 0.5 * (omega + Omega_l);
    p.alpha = (omega - Omega_l) / p.Omega;
    p.gamma = g * g;
    p.zeta = (std::sqrt(p.alpha * p.alpha + p.gamma) - p.alpha) / g;  // Eq. 3.1.9
    return p;
}

ModalResult perturbation_modes(const System& system, double tuning_threshold) {
    require_positive("tuning_threshold", tuning_threshold);
    const double tau = tuning_threshold;
    const Coupling cpl = coupling(system);
    check_truncation(system, cpl.omegas, tau);

    // ---- the numerical core (_perturbation_core)
    const Eigen::VectorXd& omegas = cpl.omegas;
    const Eigen::VectorXd& Omegas = cpl.Omegas;
    const Eigen::MatrixXd& g = cpl.g;
    const int m = static_cast<int>(omegas.size());
    const int n = static_cast<int>(Omegas.size());
    const int N = m + n;
    Eigen::VectorXd lam0(N);  // Eqs. 2.1.1-2.1.2
    lam0.head(m) = omegas.cwiseProduct(omegas);
    lam0.tail(n) = Omegas.cwiseProduct(Omegas);
    const Eigen::VectorXd sqrt_lam0 = lam0.cwiseSqrt();  // for the guard below
    // W of Eq. 1.12: W[r, m+i] = W[m+i, r] = -omega_r^2 g_ri
    Eigen::MatrixXd W = Eigen::MatrixXd::Zero(N, N);
    for (int r = 0; r < m; ++r) {
        for (int i = 0; i < n; ++i) {
            W(r, m + i) = -(omegas[r] * omegas[r]) * g(r, i);
            W(m + i, r) = W(r, m + i);
        }
    }
    // V: second order, beam block of E (Eq. 1.9): sum_r omega_r^2 g_ri g_rj
    Eigen::MatrixXd V = Eigen::MatrixXd::Zero(N, N);
    V.bottomRightCorner(n, n) =
        (lam0.head(m).asDiagonal() * g).transpose() * g;

    std::vector<int> parent(N);
    std::iota(parent.begin(), parent.end(), 0);

    // (a) item r tuned to beam mode i: |alpha_ri| <= tau |g_ri| (§3.1)
    std::vector<TunedPair> pairs;
    std::vector<char> tuned(static_cast<std::size_t>(m) * n, 0);  // tuned[r * n + i]
    for (int r = 0; r < m; ++r) {
        for (int i = 0; i < n; ++i) {
            if (g(r, i) == 0.0) continue;
            const double Om = 0.5 * (omegas[r] + Omegas[i]);
            const double alpha = (omegas[r] - Omegas[i]) / Om;
            if (std::abs(alpha) <= std::min(tau * std::abs(g(r, i)), kAlphaMax)) {
                tuned[static_cast<std::size_t>(r) * n + i] = 1;
                pairs.push_back(tuned_pair(r, i + 1, omegas[r], Omegas[i], g(r, i)));
                unite(parent, r, m + i);
            }
        }
    }

    // (b) items tuned to each other: their coupling is second order (through the beam modes
    // tuned to neither); van Vleck form, gaps bounded away from 0 by (a)
    for (int r = 0; r < m; ++r) {
        for (int s = r + 1; s < m; ++s) {
            double h = 0.0;
            for (int i = 0; i < n; ++i) {
                if (tuned[static_cast<std::size_t>(r) * n + i] ||
                    tuned[static_cast<std::size_t>(s) * n + i]) {
                    continue;
                }
                h += van_vleck(W(r, m + i), W(m + i, s), lam0[r] - lam0[m + i],
                               lam0[s] - lam0[m + i]);
            }
            if (h != 0.0 && std::abs(lam0[r] - lam0[s]) <= 2.0 * tau * std::abs(h)) {
                unite(parent, r, s);
            }
        }
    }

    // Solve every cluster. An outside state that rule (a), applied to a cluster mode instead
    // of an unperturbed state, finds tuned to it (a near-resonance the pairwise rules cannot
    // see) is merged in, and all is solved again; clusters only grow, so this ends (at worst
    // with one block of all states).
    std::vector<std::vector<int>> clusters;
    Eigen::VectorXd lam(N);
    Eigen::MatrixXd Psi(N, N);  // transformed space psi', column per mode
    std::vector<char> inP(N);
    std::vector<int> Q;
    Eigen::VectorXd num, mu;
    Eigen::MatrixXd C;
    while (true) {
        clusters = groups_of(parent);
        lam.setZero();
        Psi.setZero();
        bool merged = false;
        int col = 0;
        for (const std::vector<int>& Pa : clusters) {
            std::fill(inP.begin(), inP.end(), 0);
            for (int p : Pa) inP[p] = 1;
            Q.clear();
            for (int p = 0; p < N; ++p) {
                if (!inP[p]) Q.push_back(p);
            }
            solve_cluster(Pa, Q, lam0, W, V, tau, m, g, mu, C);
            const int k = static_cast<int>(Pa.size());
            const int nq = static_cast<int>(Q.size());
            num.resize(nq);
            for (int a = 0; a < k; ++a) {
                const double sm = std::sqrt(mu[a]);
                for (int qi = 0; qi < nq; ++qi) {
                    const int q = Q[qi];
                    double s = 0.0;  // first-order numerator (W[Q, Pa] C[:, a])_q
                    for (int b = 0; b < k; ++b) s += W(q, Pa[b]) * C(b, a);
                    num[qi] = s;
                    // guard: rule (a) between the outside state q and this cluster mode,
                    // |alpha_qa| <= tau g_qa, g_qa = |num| / (the item's eigenvalue): lam_q if
                    // q is an item, mu_a if q is a beam mode. For a single state it is rule
                    // (a) itself, so it only ever adds states to real clusters.
                    if (s == 0.0) continue;
                    const double sqq = sqrt_lam0[q];
                    const double diff = std::abs(sqq - sm), mean = 0.5 * (sqq + sm);
                    // aq = diff / mean > kAlphaMax for certain (a margin far above round-off):
                    // skip the division, the decision is the same
                    if (diff > mean * kAlphaMax * (1.0 + 1e-12)) continue;
                    const double lam_item = q < m ? lam0[q] : mu[a];
                    const double aq = diff / mean;
                    if (aq <= tau * std::abs(s) / lam_item && aq <= kAlphaMax) {
                        unite(parent, Pa[0], q);
                        merged = true;
                    }
                }
                auto psi = Psi.col(col);
                for (int b = 0; b < k; ++b) psi[Pa[b]] = C(b, a);
                for (int qi = 0; qi < nq; ++qi) {
                    // den = 0 with num != 0 is a resonance the guard has just merged
                    const double den = mu[a] - lam0[Q[qi]];
                    if (num[qi] != 0.0 && den != 0.0) psi[Q[qi]] = num[qi] / den;
                }
                lam[col] = mu[a];
                ++col;
            }
        }
        if (!merged) break;
    }

    // ascending eigenvalues; ties keep the column order (a stable sort)
    std::vector<int> order(N);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return lam[a] < lam[b]; });

    ModalResult out;
    out.method = "perturbation";
    out.frequencies.resize(N);
    out.shapes.resize(N, N);
    for (int j = 0; j < N; ++j) {
        Eigen::VectorXd psi = Psi.col(order[j]);
        // sign convention of ModalResult: largest |M^{1/2} phi| = |psi'| entry positive (the
        // first one within 1e-12 relative)
        const double big = psi.cwiseAbs().maxCoeff();
        int pick = 0;
        while (std::abs(psi[pick]) < big * (1.0 - 1e-12)) ++pick;
        if (psi[pick] < 0.0) psi = -psi;
        for (int r = 0; r < m; ++r) psi[r] *= 1.0 / std::sqrt(cpl.masses[r]);  // Eq. 1.8
        out.shapes.col(j) = psi;
        out.frequencies[j] = std::sqrt(lam[order[j]]);
    }

    for (const std::vector<int>& P : clusters) {
        if (P.size() < 2) continue;
        Cluster c;
        for (int p : P) {
            if (p < m) {
                c.items.push_back(p);
            } else {
                c.modes.push_back(p - m + 1);
            }
        }
        out.clusters.push_back(std::move(c));
    }
    std::stable_sort(pairs.begin(), pairs.end(), [](const TunedPair& a, const TunedPair& b) {
        return a.item != b.item ? a.item < b.item : a.mode < b.mode;
    });
    out.tuned_pairs = std::move(pairs);
    return out;
}

}  // namespace beamequip
