// First-order matrix-perturbation modal properties (§2.1, §3.1, clusters).
//
// Three steps: forming the clusters (rules (a) and (b) of perturbation.hpp), solving them (each
// cluster's block, the guard (c) that merges what a solved mode finds tuned to it), assembling
// the modes. The NumPy twin python/beamequip/reference/perturbation.py has the same steps; the
// comments name its function for each piece. docs/derivation.md (Part II) has the derivation.
#include "beamequip/perturbation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "beamequip/validate.hpp"
#include "per_thread.hpp"
#include "perturbation_detail.hpp"
#include "stable_sort.hpp"
#include "union_find.hpp"

namespace beamequip {

namespace {

using detail::find_root;
using detail::Groups;
using detail::groups_of;
using detail::unite;


// The van Vleck second-order coupling of k states through nq outside states (_van_vleck),
//     S(a, b) += sum_q w(q, a) w(q, b) (1/d(q, a) + 1/d(q, b)) / 2,
// w(q, a) the first-order coupling of outside state q to state a and d(q, a) their gap. A term
// is 0 when a coupling is 0 (no coupling) or a gap is exactly 0 (that outside state is resonant
// with the cluster: the merge guard takes it in before the result is used). Each S(a, b) sums
// over q in order, with the reciprocals of a row formed once. The one loop of rule (b) and of
// solve_cluster.
template <class Couplings, class Gaps, class Mat>
void add_van_vleck(int nq, int k, const Couplings& w, const Gaps& d, Mat& S) {
    using Vec = Eigen::Matrix<double, Mat::RowsAtCompileTime, 1>;
    Vec wq(k), dq(k), iq(k);
    for (int q = 0; q < nq; ++q) {
        bool coupled = false;
        for (int a = 0; a < k; ++a) {
            wq[a] = w(q, a);
            coupled = coupled || wq[a] != 0.0;
        }
        if (!coupled) continue;  // every term of this row is 0
        for (int a = 0; a < k; ++a) {
            dq[a] = d(q, a);
            iq[a] = dq[a] != 0.0 ? 1.0 / dq[a] : 0.0;
        }
        for (int a = 0; a < k; ++a) {
            for (int b = 0; b < k; ++b) {
                if (wq[a] == 0.0 || wq[b] == 0.0 || dq[a] == 0.0 || dq[b] == 0.0) continue;
                S(a, b) += 0.5 * wq[a] * wq[b] * (iq[a] + iq[b]);
            }
        }
    }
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

void coupling(const System& system, Coupling& c) {
    const Structure& st = system.structure();
    const auto& items = system.equipment();
    const int n = system.n_modes();
    const int m = static_cast<int>(items.size());
    c.masses.resize(m);
    c.omegas.resize(m);
    for (int r = 0; r < m; ++r) {
        c.masses[r] = items[r].mass();
        c.omegas[r] = std::sqrt(items[r].stiffness() / items[r].mass());
    }
    c.Omegas = system.beam_frequencies();
    const Eigen::MatrixXd& phi = system.mode_shapes_at_items();  // phi_i(x_r)
    c.g.setZero(m, n);
    for (int r = 0; r < m; ++r) {
        for (int i = 0; i < n; ++i) {
            if (st.is_node_value(i + 1, phi(r, i))) continue;  // no coupling at a node
            c.g(r, i) = std::sqrt(items[r].mass()) * phi(r, i);
        }
    }
}

// Throw if an item is tuned (rule (a)) to a mode of the structure above n_modes
// (_check_truncation). Such an item is not coupled to that mode in the truncated model, so the
// tuned splitting would be lost without a warning; the remedy is a larger n_modes.
void check_truncation(const System& system, const Eigen::VectorXd& omegas, double tau) {
    const Structure& st = system.structure();
    const int n = system.n_modes();
    const auto& items = system.equipment();
    if (items.empty()) return;
    const int top = std::min(st.mode_count(), Structure::kMaxModes);
    for (std::size_t r = 0; r < items.size(); ++r) {
        const Equipment& e = items[r];
        const double w = omegas[static_cast<Eigen::Index>(r)];
        // |alpha| <= kAlphaMax = 6 - 4 sqrt(2) puts Omega_i in [omega/sqrt(2), omega sqrt(2)]:
        // only the modes in that band (widened by 1e-9 for rounding) can be tuned. Where the
        // first mode above n_modes lies above the band, none can (the common case, decided
        // without the two bisections of modes_below)
        const double w_hi = w * std::sqrt(2.0) * (1.0 + 1e-9);
        if (n >= top || !(st.frequency(n + 1) < w_hi)) continue;
        const int lo = std::max(n + 1, st.modes_below(w / std::sqrt(2.0) * (1.0 - 1e-9)) + 1);
        const int hi = std::min(top, st.modes_below(w_hi));
        struct Found {
            int mode;
            double alpha, gamma;
        };
        std::vector<Found> found;
        for (int i = lo; i <= hi; ++i) {
            const double phi = st.mode_shape(i, e.x());
            if (st.is_node_value(i, phi)) continue;
            const double alpha = detuning(w, st.frequency(i));
            const double gri = std::sqrt(e.mass()) * phi;
            if (is_tuned(alpha, gri, tau)) found.push_back({i, alpha, gri * gri});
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
            const int item = static_cast<int>(r);
            throw InvalidArgument("n_modes",
                                  ">= " + std::to_string(need) + " to include beam mode(s) " +
                                      int_list(modes) + ", to which " + item_name(item) +
                                      " is tuned (mode " + std::to_string(found[best].mode) +
                                      ": alpha = " + format_value(found[best].alpha) +
                                      ", gamma = " + format_value(found[best].gamma) + ")",
                                  std::to_string(n), static_cast<double>(n), item);
        }
    }
}

// The inputs of the numerical core in the transformed space (Eq. 1.9): lam0 (N), and the
// item-beam block of W (Eq. 1.12), Wg(r, i) = W[r, m+i] = W[m+i, r] = -omega_r^2 g_ri. W is
// zero within the item block and within the beam block, so only this block is stored. V
// (second order, nonzero in the beam block only) is formed entry by entry where a cluster
// needs it (a sum over the items in their order: the matrix product of the reference to
// round-off).
struct Core {
    int m = 0, n = 0, N = 0;
    Eigen::VectorXd lam0;  // Eqs. 2.1.1-2.1.2
    Eigen::VectorXd sqrt_lam0;
    Eigen::MatrixXd Wg;    // (m, n)
    const Eigen::MatrixXd* g = nullptr;
    // A cluster with an eigenvalue that is not positive is solved on its block of E instead of
    // refused (the pole model's modes: solve_cluster), and counted in blocks_solved (reset by
    // perturbation_core; mutable: solve_cluster reads the core as const otherwise).
    bool ritz_refused = false;
    mutable int blocks_solved = 0;

    double W(int p, int q) const {
        if (p < m) return q >= m ? Wg(p, q - m) : 0.0;
        return q < m ? Wg(q, p - m) : 0.0;
    }
    // V[m+i, m+j] = sum_r omega_r^2 g_ri g_rj, 0 if p or q is an item
    double V(int p, int q) const {
        if (p < m || q < m) return 0.0;
        const Eigen::MatrixXd& G = *g;
        const int i = p - m, j = q - m;
        double s = 0.0;
        for (int r = 0; r < m; ++r) s += (lam0[r] * G(r, i)) * G(r, j);
        return s;
    }
};

void make_core(const Coupling& cpl, Core& core) {
    const int m = core.m = static_cast<int>(cpl.omegas.size());
    const int n = core.n = static_cast<int>(cpl.Omegas.size());
    core.N = m + n;
    core.g = &cpl.g;
    core.lam0.resize(core.N);  // Eqs. 2.1.1-2.1.2
    core.lam0.head(m) = cpl.omegas.cwiseProduct(cpl.omegas);
    core.lam0.tail(n) = cpl.Omegas.cwiseProduct(cpl.Omegas);
    core.sqrt_lam0 = core.lam0.cwiseSqrt();
    // W of Eq. 1.12: W[r, m+i] = W[m+i, r] = -omega_r^2 g_ri
    core.Wg.resize(m, n);
    for (int r = 0; r < m; ++r) {
        for (int i = 0; i < n; ++i) core.Wg(r, i) = -(cpl.omegas[r] * cpl.omegas[r]) * cpl.g(r, i);
    }
}

// A cluster eigenvalue <= 0: the coupling is too large for the method (_check_positive).
// The first-order block drops the O(gamma) terms that keep E (Eq. 1.9) positive definite; a
// pair's block [[w^2, -w Om g], [-w Om g, W_l^2]] stays positive definite only while
// Om^2 g^2 < W_l^2 (tuned: gamma < 1).
template <class Vec>
void check_positive(const Vec& mu, const int* Pa, int k, int m, const Eigen::MatrixXd& g) {
    if ((mu.array() > 0.0).all()) return;
    std::vector<int> items, modes;
    for (int a = 0; a < k; ++a) {
        const int p = Pa[a];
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
    // The block's eigenvalues carry the second-order coupling through the states outside it: a
    // heavy item outside, on the block's beam modes, can make one negative while the block's own
    // gamma is small. The largest gamma on those modes is then the one reported.
    int culprit = items.empty() ? -1 : items.front();
    bool outside = false;
    for (int r = 0; r < m; ++r) {
        if (std::find(items.begin(), items.end(), r) != items.end()) continue;
        for (int i : modes) {
            if (g(r, i - 1) * g(r, i - 1) > gam) {
                gam = g(r, i - 1) * g(r, i - 1);
                culprit = r;
                outside = true;
            }
        }
    }
    const std::string through =
        outside ? " from its coupling through equipment " + int_list({culprit}) +
                      " on the same modes"
                : "";
    throw InvalidArgument("gamma",
                          "small for method='perturbation' (the first-order block of equipment " +
                              int_list(items) + " and beam modes " + int_list(modes) +
                              " has the eigenvalue " + format_value(mu.minCoeff()) + " <= 0" +
                              through + "; use method='exact')",
                          format_value(gam), gam, culprit);
}

// Symmetric eigen-decomposition, eigenvalues ascending (numpy.linalg.eigh).
template <class Mat, class Vec>
void eigh(const Mat& A, Vec& values, Mat& vectors) {
    Eigen::SelfAdjointEigenSolver<Mat> solver(A);
    if (solver.info() != Eigen::Success) {
        throw std::runtime_error(
            "perturbation_modes: the symmetric eigen-solver of a cluster block did not converge");
    }
    values = solver.eigenvalues();
    vectors = solver.eigenvectors();
}

// Eigenpairs of one cluster of k >= 2 states (_solve_cluster): its first-order block, split
// at second order where needed. mu (k) and unit eigenvectors C (k, k) in the cluster's states
// Pa; Q (nq) are the states outside. (A single state gives (lam0_p, [1]), Eqs. 2.1.1-2.1.2:
// solve_clusters handles it inline.) Block eigenvalues that first order leaves degenerate
// on the scale of the second-order coupling S (|mu_a - mu_b| <= 2 tau |S_ab|) are grouped,
// and each group is re-diagonalized with diag(mu) + S (degenerate perturbation theory at the
// next order). K = 2 (the common tuned pair) uses fixed-size matrices, K = Eigen::Dynamic the
// general block; both perform the same operations.
template <int K>
void solve_cluster(const int* Pa, int k, const int* Q, int nq, const Core& c, double tau,
                   Eigen::Matrix<double, K, 1>& mu, Eigen::Matrix<double, K, K>& C) {
    using Mat = Eigen::Matrix<double, K, K>;
    using Vec = Eigen::Matrix<double, K, 1>;
    const int m = c.m;
    const Eigen::VectorXd& lam0 = c.lam0;
    // First-order block: H_P plus the item-beam couplings -omega_r Omega_ri g_ri,
    // Omega_ri = (omega_r + Omega_i)/2 (the pair's Omega of §3.1). The exact reduction of
    // Eq. 1.7 couples with omega_r lambda^{1/2} g_ri and has no O(gamma) diagonal term; W's
    // -omega_r^2 g_ri is the same to first order (docs/derivation.md (Part II) §3).
    Vec sq(k);
    for (int a = 0; a < k; ++a) sq[a] = c.sqrt_lam0[Pa[a]];
    Mat B = Mat::Zero(k, k);
    for (int a = 0; a < k; ++a) B(a, a) = lam0[Pa[a]];
    for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) {
            if ((Pa[a] < m && m <= Pa[b]) || (Pa[b] < m && m <= Pa[a])) {
                const double w_item = Pa[a] < m ? sq[a] : sq[b];
                B(a, b) = c.W(Pa[a], Pa[b]) * 0.5 * (sq[a] + sq[b]) / w_item;
            }
        }
    }
    eigh(B, mu, C);
    // The coupling too strong for the method (an eigenvalue not positive, here or after the
    // second-order split below): for the pole model the cluster is solved instead on its block
    // of E itself (Eq. 1.12: diag(lam0) + W + V on its states, a principal block of
    // M^-1/2 K M^-1/2, so positive definite), a Rayleigh-Ritz approximation whose poles the
    // refinement then makes exact (docs/derivation.md Part IV §2, "Clusters first order
    // refuses"). No second-order split: V is in the block.
    auto ritz_block = [&] {
        for (int a = 0; a < k; ++a) {
            for (int b = 0; b < k; ++b) {
                B(a, b) = (a == b ? lam0[Pa[a]] : 0.0) + c.W(Pa[a], Pa[b]) + c.V(Pa[a], Pa[b]);
            }
        }
        eigh(B, mu, C);
        check_positive(mu, Pa, k, m, *c.g);
        ++c.blocks_solved;
    };
    if (c.ritz_refused && !(mu.array() > 0.0).all()) return ritz_block();
    check_positive(mu, Pa, k, m, *c.g);
    // second-order operator between block eigenvectors: C^T V_P C plus the van Vleck coupling
    // through the outside states, WQ = W[Q, Pa] C (the coupling of outside state q to vector a)
    Mat VP(k, k);  // V[Pa, Pa]
    for (int a = 0; a < k; ++a) {
        for (int b = 0; b < k; ++b) VP(a, b) = c.V(Pa[a], Pa[b]);
    }
    Mat S = C.transpose() * VP * C;
    const auto gap = [&](int qi, int a) { return mu[a] - lam0[Q[qi]]; };
    if constexpr (K == 2) {
        const auto coupling = [&](int qi, int a) {
            return c.W(Q[qi], Pa[0]) * C(0, a) + c.W(Q[qi], Pa[1]) * C(1, a);
        };
        add_van_vleck(nq, k, coupling, gap, S);
    } else {
        Eigen::MatrixXd WP(nq, k);  // W[Q, Pa]
        for (int qi = 0; qi < nq; ++qi) {
            for (int b = 0; b < k; ++b) WP(qi, b) = c.W(Q[qi], Pa[b]);
        }
        const Eigen::MatrixXd WQ = WP * C;  // (|Q|, k)
        add_van_vleck(nq, k, [&](int qi, int a) { return WQ(qi, a); }, gap, S);
    }
    S = (0.5 * (S + S.transpose())).eval();
    // Degenerate on the scale of the second-order coupling, or exactly degenerate (the
    // eigen-solver's basis of an exactly degenerate pair may happen to diagonalize S,
    // S_ab = 0, and the pair must still get its second-order split: without this the
    // result depended on the order in which identical items were listed).
    auto degenerate = [&](int a, int b) {
        return std::abs(mu[a] - mu[b]) <= 1e-12 * std::max(std::abs(mu[a]), std::abs(mu[b]));
    };
    auto joined = [&](int a, int b) {
        const double gap_ab = std::abs(mu[a] - mu[b]);
        return (S(a, b) != 0.0 && gap_ab <= 2.0 * tau * std::abs(S(a, b))) || degenerate(a, b);
    };
    if constexpr (K == 2) {
        if (joined(0, 1)) {  // the one group {0, 1}
            Mat A;  // diag(mu) + S
            for (int a = 0; a < 2; ++a) {
                for (int b = 0; b < 2; ++b) A(a, b) = S(a, b) + (a == b ? mu[a] : 0.0);
            }
            Vec nu;
            Mat R;
            eigh(A, nu, R);
            const Mat CR = C * R;
            C = CR;
            mu = nu;
        }
    } else {
        // Exactly degenerate eigenvalues first form classes (their eigen-solver basis is
        // arbitrary, so nothing may depend on it); two classes join when their gap is within
        // 2 tau times ||S_{G1,G2}||_F, which no rotation inside a class changes (for single
        // states: |S_ab|, the rule of `joined`). Without the classes the grouping, and the
        // frequencies, depended on the order in which identical items were listed.
        std::vector<int> parent(k);
        std::iota(parent.begin(), parent.end(), 0);
        for (int a = 0; a < k; ++a) {
            for (int b = a + 1; b < k; ++b) {
                if (degenerate(a, b)) unite(parent, a, b);
            }
        }
        Groups classes;
        groups_of(parent, classes);
        for (int ci = 0; ci < classes.count(); ++ci) {
            for (int cj = ci + 1; cj < classes.count(); ++cj) {
                double gap_cc = HUGE_VAL, ss = 0.0;
                for (int x = 0; x < classes.size_of(ci); ++x) {
                    for (int y = 0; y < classes.size_of(cj); ++y) {
                        const int a = classes.of(ci)[x], b = classes.of(cj)[y];
                        gap_cc = std::min(gap_cc, std::abs(mu[a] - mu[b]));
                        ss += S(a, b) * S(a, b);
                    }
                }
                const double coupling = std::sqrt(ss);
                if (coupling != 0.0 && gap_cc <= 2.0 * tau * coupling) {
                    unite(parent, classes.of(ci)[0], classes.of(cj)[0]);
                }
            }
        }
        Groups groups;
        groups_of(parent, groups);
        for (int gi = 0; gi < groups.count(); ++gi) {
            const int kg = groups.size_of(gi);
            if (kg < 2) continue;
            const int* G = groups.of(gi);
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
    }
    if (c.ritz_refused && !(mu.array() > 0.0).all()) return ritz_block();
    check_positive(mu, Pa, k, m, *c.g);
}

// ------------------------------------------------------------ step 1: forming the clusters
// Rules (a) and (b) of perturbation.hpp as unions in `parent` (_form_clusters); the rule-(a)
// pairs in the order found (by item, then mode) in `pairs`; `tuned` is a buffer.
void form_clusters(const Core& core, const Coupling& cpl, double tau, std::vector<int>& parent,
                   std::vector<TunedPair>& pairs, std::vector<char>& tuned) {
    const int m = core.m, n = core.n;
    const Eigen::VectorXd& omegas = cpl.omegas;
    const Eigen::VectorXd& Omegas = cpl.Omegas;
    const Eigen::MatrixXd& g = cpl.g;
    parent.resize(core.N);
    std::iota(parent.begin(), parent.end(), 0);

    // (a) item r tuned to beam mode i (§3.1)
    pairs.clear();
    tuned.assign(static_cast<std::size_t>(m) * n, 0);  // tuned[r * n + i]
    for (int r = 0; r < m; ++r) {
        for (int i = 0; i < n; ++i) {
            if (g(r, i) == 0.0) continue;
            if (is_tuned(detuning(omegas[r], Omegas[i]), g(r, i), tau)) {
                tuned[static_cast<std::size_t>(r) * n + i] = 1;
                pairs.push_back(tuned_pair(r, i + 1, omegas[r], Omegas[i], g(r, i)));
                unite(parent, r, m + i);
            }
        }
    }

    // (b) items tuned to each other: their coupling is second order, the van Vleck coupling
    // through the beam modes tuned to neither (gaps bounded away from 0 by (a))
    for (int r = 0; r < m; ++r) {
        for (int s = r + 1; s < m; ++s) {
            const int rs[2] = {r, s};
            const auto coupling = [&](int i, int a) {
                const int item = rs[a];
                const bool skip = tuned[static_cast<std::size_t>(r) * n + i] ||
                                  tuned[static_cast<std::size_t>(s) * n + i];
                return skip ? 0.0 : core.Wg(item, i);
            };
            const auto gap = [&](int i, int a) { return core.lam0[rs[a]] - core.lam0[m + i]; };
            Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
            add_van_vleck(n, 2, coupling, gap, S);
            const double h = S(0, 1);
            if (h != 0.0 && std::abs(core.lam0[r] - core.lam0[s]) <= 2.0 * tau * std::abs(h)) {
                unite(parent, r, s);
            }
        }
    }
}

// ------------------------------------------------------------ step 2: solving the clusters
// Every mode in the transformed space psi' (column per mode, in cluster order) and its
// eigenvalue; the clusters as finally merged.
struct SolvedModes {
    Eigen::VectorXd lam;
    Eigen::MatrixXd Psi;
    Groups clusters;
    // buffers of solve_clusters
    std::vector<char> inP;
    std::vector<int> Q;
    Eigen::VectorXd num, muX;
    Eigen::MatrixXd CX;
};

// Solve every cluster (_solve_clusters). An outside state that rule (a), applied to a cluster
// mode instead of an unperturbed state, finds tuned to it (a near-resonance the pairwise rules
// cannot see) is merged in, and all is solved again; clusters only grow, so this ends (at
// worst with one block of all states). With want_shapes false only the clusters are formed
// (the same checks and errors), no mode is stored.
void solve_clusters(const Core& core, double tau, std::vector<int>& parent, bool want_shapes,
                    SolvedModes& out) {
    const int m = core.m, N = core.N;
    const Eigen::VectorXd& lam0 = core.lam0;
    const Eigen::VectorXd& sqrt_lam0 = core.sqrt_lam0;
    const Eigen::MatrixXd& Wg = core.Wg;
    Groups& clusters = out.clusters;
    Eigen::VectorXd& lam = out.lam;
    Eigen::MatrixXd& Psi = out.Psi;
    if (want_shapes) {
        lam.resize(N);
        Psi.resize(N, N);
    }
    std::vector<char>& inP = out.inP;
    inP.resize(N);
    std::vector<int>& Q = out.Q;
    Q.reserve(N);
    Eigen::VectorXd& num = out.num;
    num.resize(N);
    Eigen::Vector2d mu2;
    Eigen::Matrix2d C2;
    Eigen::VectorXd& muX = out.muX;
    Eigen::MatrixXd& CX = out.CX;
    bool merged = false;
    int col = 0;
    // guard (c): rule (a) between the outside state q and a cluster mode (eigenvalue mu_a,
    // sqrt(mu_a) = sm, first-order numerator s != 0 of q), with the coupling
    // g_qa = s / (the item's eigenvalue): lam_q if q is an item, mu_a if q is a beam mode.
    // For a single state it is rule (a) itself, so it only ever adds states to real clusters.
    auto guard = [&](int root, int q, double s, double sm, double mu_a) {
        const double sqq = sqrt_lam0[q];
        const double diff = std::abs(sqq - sm), mean = 0.5 * (sqq + sm);
        // the detuning diff / mean > kAlphaMax for certain (a margin far above round-off):
        // skip the division, the decision is the same
        if (diff > mean * kAlphaMax * (1.0 + 1e-12)) return;
        const double lam_item = q < m ? lam0[q] : mu_a;
        if (is_tuned(diff / mean, s / lam_item, tau)) {
            unite(parent, root, q);
            merged = true;
        }
    };
    // the guard and the first-order components (Eqs. 2.1.3-2.1.5) of a solved cluster's modes
    auto finish = [&](const int* Pa, int k, const auto& mu, const auto& C) {
        const int nq = static_cast<int>(Q.size());
        for (int a = 0; a < k; ++a) {
            const double sm = std::sqrt(mu[a]);
            for (int qi = 0; qi < nq; ++qi) {
                const int q = Q[qi];
                double s = 0.0;  // first-order numerator (W[Q, Pa] C[:, a])_q
                for (int b = 0; b < k; ++b) s += core.W(q, Pa[b]) * C(b, a);
                num[qi] = s;
                if (s != 0.0) guard(Pa[0], q, s, sm, mu[a]);
            }
            if (want_shapes) {
                auto psi = Psi.col(col);
                for (int b = 0; b < k; ++b) psi[Pa[b]] = C(b, a);
                for (int qi = 0; qi < nq; ++qi) {
                    // den = 0 with num != 0 is a resonance the guard has just merged
                    const double den = mu[a] - lam0[Q[qi]];
                    if (num[qi] != 0.0 && den != 0.0) psi[Q[qi]] = num[qi] / den;
                }
                lam[col] = mu[a];
            }
            ++col;
        }
    };
    while (true) {
        groups_of(parent, clusters);
        if (want_shapes) {
            lam.setZero();
            Psi.setZero();
        }
        merged = false;
        col = 0;
        for (int c = 0; c < clusters.count(); ++c) {
            const int* Pa = clusters.of(c);
            const int k = clusters.size_of(c);
            if (k == 1) {
                // a single state p: mu = lam0_p, C = [1]; W couples it only to the other block
                // (items to beam modes), every other numerator is 0
                const int p = Pa[0];
                const double mu = lam0[p], sm = std::sqrt(mu);
                const int qlo = p < m ? m : 0, qhi = p < m ? N : m;
                double* psi = want_shapes ? Psi.col(col).data() : nullptr;
                if (psi) psi[p] = 1.0;
                for (int q = qlo; q < qhi; ++q) {
                    const double s = p < m ? Wg(p, q - m) : Wg(q, p - m);
                    if (s == 0.0) continue;
                    guard(p, q, s, sm, mu);
                    const double den = mu - lam0[q];
                    if (psi && den != 0.0) psi[q] = s / den;
                }
                if (want_shapes) lam[col] = mu;
                ++col;
                continue;
            }
            std::fill(inP.begin(), inP.end(), 0);
            for (int a = 0; a < k; ++a) inP[Pa[a]] = 1;
            Q.clear();
            for (int p = 0; p < N; ++p) {
                if (!inP[p]) Q.push_back(p);
            }
            const int nq = static_cast<int>(Q.size());
            if (k == 2) {
                solve_cluster<2>(Pa, k, Q.data(), nq, core, tau, mu2, C2);
                finish(Pa, k, mu2, C2);
            } else {
                solve_cluster<Eigen::Dynamic>(Pa, k, Q.data(), nq, core, tau, muX, CX);
                finish(Pa, k, muX, CX);
            }
        }
        if (!merged) break;
    }
}

// ------------------------------------------------------------ step 3: assembling the modes
// Frequencies ascending, shapes back in Y = (u, U) with the sign convention of ModalResult
// (_assemble_modes), or with the signs the clusters' solves gave them (signed false). `order`,
// `sort_buffer` and `inv_sqrt_mass` are buffers.
void assemble_modes(const System& system, const Coupling& cpl, const SolvedModes& solved,
                    bool signed_shapes, ModalResult& out, std::vector<int>& order,
                    std::vector<int>& sort_buffer, Eigen::VectorXd& inv_sqrt_mass) {
    const int m = static_cast<int>(cpl.omegas.size());
    const int N = static_cast<int>(solved.lam.size());
    // ascending eigenvalues; ties keep the column order (a stable sort)
    order.resize(static_cast<std::size_t>(N));
    std::iota(order.begin(), order.end(), 0);
    detail::stable_sort(order.begin(), order.end(),
                        [&](int a, int b) { return solved.lam[a] < solved.lam[b]; }, sort_buffer);
    out.frequencies.resize(N);
    out.shapes.resize(N, N);
    inv_sqrt_mass.resize(m);
    for (int r = 0; r < m; ++r) inv_sqrt_mass[r] = 1.0 / std::sqrt(cpl.masses[r]);
    for (int j = 0; j < N; ++j) {
        auto psi = out.shapes.col(j);
        psi = solved.Psi.col(order[j]);
        for (int r = 0; r < m; ++r) psi[r] *= inv_sqrt_mass[r];  // Eq. 1.8
        out.frequencies[j] = std::sqrt(solved.lam[order[j]]);
    }
    // the sign convention of ModalResult
    if (signed_shapes) normalize_signs(system.mass_diagonal(), out.shapes);
}

// The clusters of more than one state, in the order of their first state, in `out` (its
// clusters' storage reused).
void cluster_list(const Groups& clusters, int m, std::vector<Cluster>& out) {
    std::size_t nc = 0;
    for (int c = 0; c < clusters.count(); ++c) {
        if (clusters.size_of(c) < 2) continue;
        const int* P = clusters.of(c);
        if (out.size() <= nc) out.resize(nc + 1);
        Cluster& cl = out[nc++];
        cl.items.clear();
        cl.modes.clear();
        for (int a = 0; a < clusters.size_of(c); ++a) {
            if (P[a] < m) {
                cl.items.push_back(P[a]);
            } else {
                cl.modes.push_back(P[a] - m + 1);
            }
        }
    }
    out.resize(nc);
}

// What perturbation_core assembles besides the tuned pairs and the clusters.
enum class Shapes { none, any_sign, signed_ };

// The buffers of one analysis, kept per thread from call to call (workspace()): an analysis of
// a system of the size of the last one allocates nothing for them (the general block of a
// cluster of more than two states still allocates in its eigen-solve).
struct Workspace {
    Coupling cpl;
    Core core;
    std::vector<int> parent, order, order_buffer;
    std::vector<TunedPair> pairs_buffer;
    std::vector<char> tuned;
    SolvedModes solved;
    Eigen::VectorXd inv_sqrt_mass;
};

Workspace& workspace() { return detail::per_thread<Workspace>(); }

// perturbation_modes into `out`, whose storage is reused (every member is written); with
// Shapes::none only the tuned pairs and the clusters (the same checks and errors; the mode
// shapes are not assembled, and out's are emptied).
void perturbation_core(const System& system, double tuning_threshold, Shapes shapes,
                       ModalResult& out, bool ritz_refused = false,
                       bool* strong_coupling = nullptr) {
    const bool want_shapes = shapes != Shapes::none;
    require_positive("tuning_threshold", tuning_threshold);
    const double tau = tuning_threshold;
    Workspace& ws = workspace();
    const Coupling& cpl = ws.cpl;
    coupling(system, ws.cpl);
    check_truncation(system, cpl.omegas, tau);
    const Core& core = ws.core;
    make_core(cpl, ws.core);
    ws.core.ritz_refused = ritz_refused;
    ws.core.blocks_solved = 0;
    std::vector<TunedPair>& pairs = out.tuned_pairs;
    form_clusters(core, cpl, tau, ws.parent, pairs, ws.tuned);
    solve_clusters(core, tau, ws.parent, want_shapes, ws.solved);
    if (strong_coupling) *strong_coupling = core.blocks_solved > 0;

    out.method = "perturbation";
    detail::stable_sort(pairs.begin(), pairs.end(),
                        [](const TunedPair& a, const TunedPair& b) {
                            return a.item != b.item ? a.item < b.item : a.mode < b.mode;
                        },
                        ws.pairs_buffer);
    cluster_list(ws.solved.clusters, static_cast<int>(cpl.omegas.size()), out.clusters);
    if (want_shapes) {
        assemble_modes(system, cpl, ws.solved, shapes == Shapes::signed_, out, ws.order,
                       ws.order_buffer, ws.inv_sqrt_mass);
    } else {
        out.frequencies.resize(0);
        out.shapes.resize(0, 0);
    }
}

ModalResult perturbation_core(const System& system, double tuning_threshold, Shapes shapes) {
    ModalResult out;
    perturbation_core(system, tuning_threshold, shapes, out);
    return out;
}

}  // namespace

TunedPair tuned_pair(int item, int mode, double omega, double Omega_l, double g) {
    require_positive("omega", omega);
    require_positive("Omega_l", Omega_l);
    require_finite("g", g);
    if (g == 0.0) {
        throw InvalidArgument("g",
                              "nonzero (" + item_name(item) + " at a node of beam mode " +
                                  std::to_string(mode) + " has gamma = 0 and zeta undefined)",
                              format_value(g), g, item);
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
    return perturbation_core(system, tuning_threshold, Shapes::signed_);
}

std::vector<TunedPair> perturbation_tuned_pairs(const System& system, double tuning_threshold) {
    return perturbation_core(system, tuning_threshold, Shapes::none).tuned_pairs;
}

ModalResult perturbation_structure(const System& system, double tuning_threshold) {
    return perturbation_core(system, tuning_threshold, Shapes::none);
}

namespace detail {
void perturbation_modes_any_sign(const System& system, double tuning_threshold, ModalResult& out,
                                 bool ritz_refused, bool* strong_coupling) {
    perturbation_core(system, tuning_threshold, Shapes::any_sign, out, ritz_refused,
                      strong_coupling);
}

void perturbation_structure(const System& system, double tuning_threshold, ModalResult& out) {
    perturbation_core(system, tuning_threshold, Shapes::none, out);
}
}  // namespace detail

}  // namespace beamequip
