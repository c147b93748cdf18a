// The pole–residue model of the item displacements: exact, first-order, refined.
// docs/derivation.md (Part IV) §1–2 derives every formula used here.
#include "beamequip/poles.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <type_traits>

#include "beamequip/constants.hpp"
#include "beamequip/modal.hpp"
#include "beamequip/perturbation.hpp"
#include "beamequip/validate.hpp"
#include "characteristic.hpp"
#include "mode_polish.hpp"
#include "per_thread.hpp"
#include "perturbation_detail.hpp"
#include "ritz_pair.hpp"
#include "stable_sort.hpp"
#include "union_find.hpp"

namespace beamequip {

namespace {

using cd = std::complex<double>;

// The modal load factor β = b / (M (s − s̄)) = b / (2 i M Im s) of a complex pole s of a single
// mode M s² + C s + K = 0 (load factor b), as −i b / (2 M Im s): the value of the complex
// division, without its call.
cd single_mode_beta(double b, double M, cd s) { return {0.0, -b / (M * (2.0 * s.imag()))}; }

// The unperturbed state a (complex) mode shape is mostly made of: argmax |M̄^{1/2} ψ|.
template <class Vec>
int dominant_state(const Eigen::VectorXd& sqrt_mass, const Vec& psi) {
    Eigen::Index k = 0;
    // |ψ_p| as sqrt(|ψ_p|²): no hypot call per entry (its overflow guard is not needed at
    // mode-shape scales)
    (sqrt_mass.array() * psi.array().abs2().sqrt()).maxCoeff(&k);
    return static_cast<int>(k);
}

// The buffers of sort_model.
struct SortBuffers {
    std::vector<Eigen::Index> order, merge;
    PoleModel sorted;  // the permuted members, exchanged with the model's
};

// Sort the poles by frequency (Im s, then Re s) and drop nothing. The permuted members are
// written into `buf.sorted` and exchanged with the model's, so both keep their storage.
void sort_model(PoleModel& pm, SortBuffers& buf) {
    const Eigen::Index nP = pm.poles.size();
    std::vector<Eigen::Index>& order = buf.order;
    order.resize(static_cast<std::size_t>(nP));
    std::iota(order.begin(), order.end(), Eigen::Index{0});
    auto less = [&](Eigen::Index a, Eigen::Index b) {
        const double fa = std::norm(pm.poles[a]), fb = std::norm(pm.poles[b]);
        return fa < fb || (fa == fb && pm.poles[a].imag() < pm.poles[b].imag());
    };
    if (std::is_sorted(order.begin(), order.end(), less)) return;
    detail::stable_sort(order.begin(), order.end(), less, buf.merge);
    PoleModel& out = buf.sorted;
    out.poles.resize(nP);
    out.weights.resize(nP);
    out.residues.resize(pm.residues.rows(), nP);
    out.all_residues.resize(pm.all_residues.rows(), pm.all_residues.size() ? nP : 0);
    out.first_order_error.resize(nP);
    out.states.resize(static_cast<std::size_t>(nP));
    out.exact.resize(static_cast<std::size_t>(nP));
    out.groups.resize(static_cast<std::size_t>(nP));
    for (Eigen::Index j = 0; j < nP; ++j) {
        const Eigen::Index o = order[static_cast<std::size_t>(j)];
        out.poles[j] = pm.poles[o];
        out.weights[j] = pm.weights[o];
        out.residues.col(j) = pm.residues.col(o);
        if (pm.all_residues.size()) out.all_residues.col(j) = pm.all_residues.col(o);
        out.first_order_error[j] = pm.first_order_error[o];
        out.states[static_cast<std::size_t>(j)] = pm.states[static_cast<std::size_t>(o)];
        out.exact[static_cast<std::size_t>(j)] = pm.exact[static_cast<std::size_t>(o)];
        out.groups[static_cast<std::size_t>(j)] = pm.groups[static_cast<std::size_t>(o)];
    }
    pm.poles.swap(out.poles);
    pm.weights.swap(out.weights);
    pm.residues.swap(out.residues);
    pm.all_residues.swap(out.all_residues);
    pm.first_order_error.swap(out.first_order_error);
    pm.states.swap(out.states);
    pm.exact.swap(out.exact);
    pm.groups.swap(out.groups);
}

// Poles, each with its physical mode shape ψ (N) and modal load factor β (u = Σ w Re[ψ β q]).
// clear() keeps the shapes' storage for the next poles.
struct PoleList {
    std::vector<cd> poles;
    std::vector<double> weights;
    std::vector<Eigen::VectorXcd> shapes;  // shapes[0, size()) are the poles'; the rest spare
    std::vector<cd> betas;

    std::size_t size() const { return poles.size(); }
    void clear() {
        poles.clear();
        weights.clear();
        betas.clear();
    }
    // Append the pole s (weight w, load factor β); returns its shape, of N entries, to be
    // written by the caller.
    Eigen::VectorXcd& add(cd s, double w, cd beta, Eigen::Index N) {
        poles.push_back(s);
        weights.push_back(w);
        betas.push_back(beta);
        if (shapes.size() < poles.size()) shapes.emplace_back();
        Eigen::VectorXcd& psi = shapes[poles.size() - 1];
        psi.resize(N);
        return psi;
    }
};

// Append the pole s (weight w) with the physical shape ψ = F y (F real: the real and imaginary
// parts of y as two real products) and load factor β. A block's damping Φ_gᵀ C̄ Φ_g is positive
// semi-definite (every damper non-negative), so none of its poles lies right of the imaginary
// axis: an undamped block's poles come out of the non-symmetric eigen-solve with real parts of
// round-off of either sign, and a positive one, a negative damping ratio, is taken as 0.
template <class Vec>
void append_pole(PoleList& out, cd s, double w, const Eigen::MatrixXd& F, const Vec& y, cd beta) {
    s.real(std::min(s.real(), 0.0));
    Eigen::VectorXcd& psi = out.add(s, w, beta, F.rows());
    // ψ_p = Σ_a F(p, a) y_a, summed in the order of a (no temporary for the product)
    for (Eigen::Index p = 0; p < F.rows(); ++p) {
        double re = 0.0, im = 0.0;
        for (Eigen::Index a = 0; a < F.cols(); ++a) {
            re += F(p, a) * y[a].real();
            im += F(p, a) * y[a].imag();
        }
        psi[p] = cd(re, im);
    }
}

// A single mode damped exactly critically: its two real roots coincide, and a double pole has
// no residue (its response is t e^{st}). The perturbation analysis refuses it, naming the
// parameter (the envelope estimate then takes the exact model, whose eigen-solution splits it).
[[noreturn]] void critical_mode(const System& system, int state) {
    const std::string req =
        "other than exactly critical for the first-order pole model (a double pole has no "
        "residue; the exact model splits it)";
    const int m = system.n_equipment();
    if (state < m) {
        const Equipment& e = system.equipment()[static_cast<std::size_t>(state)];
        fail_item(state, "damping", req, e.damping());
    }
    fail(system.damping_parameter(state - m), req, system.damping_ratios()[state - m]);
}

// Append the poles of the damped block M ÿ + C ẏ + K y = b p (k generalized coordinates y,
// physical shape F y): complex ones with weight 2 (Im > 0 kept), real ones with weight 1.
// Kk: the block's size at compile time (2, the tuned pair: solved in closed form where
// pair_poles applies, else no heap allocation in the eigen-solve), or Eigen::Dynamic; the same
// operations either way.
template <int Kk>
void block_poles(const Eigen::Matrix<double, Kk, Kk>& M, const Eigen::Matrix<double, Kk, Kk>& C,
                 const Eigen::Matrix<double, Kk, Kk>& K, const Eigen::Matrix<double, Kk, 1>& b,
                 const Eigen::MatrixXd& F, PoleList& out) {
    constexpr int S = Kk == Eigen::Dynamic ? Eigen::Dynamic : 2 * Kk;
    using MatS = Eigen::Matrix<double, S, S>;
    using VecS = Eigen::Matrix<double, S, 1>;
    const Eigen::Index k = M.rows();
    if (k == 1) {
        // closed form of M s² + C s + K = 0
        const double Mm = M(0, 0), Cc = C(0, 0), Kk0 = K(0, 0);
        const double disc = Cc * Cc - 4.0 * Mm * Kk0;
        if (disc < 0.0) {
            const cd s(-Cc / (2.0 * Mm), std::sqrt(-disc) / (2.0 * Mm));
            out.add(s, 2.0, single_mode_beta(b[0], Mm, s), F.rows()) =
                F.col(0).template cast<cd>();
        } else {
            const double q = std::sqrt(disc);
            const double s1 = (-Cc + q) / (2.0 * Mm), s2 = (-Cc - q) / (2.0 * Mm);
            for (double sj : {s1, s2}) {
                const double so = sj == s1 ? s2 : s1;
                out.add(cd(sj, 0.0), 1.0, cd(b[0] / (Mm * (sj - so)), 0.0), F.rows()) =
                    F.col(0).template cast<cd>();
            }
        }
        return;
    }
    if constexpr (Kk == 2) {
        detail::PairPoles pp;
        if (detail::pair_poles(M, C, K, b, pp)) {
            for (int q = 0; q < 2; ++q) append_pole(out, pp.s[q], 2.0, F, pp.y[q], pp.beta[q]);
            return;
        }
    }
    // the state (w̄ y, ẏ), w̄² the mean of the block's eigenvalues: both halves of the state
    // matrix of one size, so that the eigen-solver keeps its digits at high frequencies
    MatS A = MatS::Zero(2 * k, 2 * k);
    const Eigen::LLT<Eigen::Matrix<double, Kk, Kk>> Ml(M);
    const double wbar = std::sqrt(std::max((K.diagonal().array() / M.diagonal().array()).mean(), 1e-300));
    A.topRightCorner(k, k).setIdentity();
    A.topRightCorner(k, k) *= wbar;
    A.bottomLeftCorner(k, k) = -Ml.solve(K) / wbar;
    A.bottomRightCorner(k, k) = -Ml.solve(C);
    VecS B = VecS::Zero(2 * k);
    B.tail(k) = Ml.solve(b);
    Eigen::EigenSolver<MatS> es(A);
    if (es.info() != Eigen::Success) {
        throw std::runtime_error("first-order pole model: the eigen-solver of a Ritz block failed");
    }
    const Eigen::Matrix<cd, S, S> V = es.eigenvectors();
    const Eigen::Matrix<cd, S, 1> lam = es.eigenvalues();
    const Eigen::Matrix<cd, S, 1> beta = V.partialPivLu().solve(B.template cast<cd>());
    for (Eigen::Index j = 0; j < 2 * k; ++j) {
        const bool real = lam[j].imag() == 0.0;
        if (!(lam[j].imag() > 0.0) && !real) continue;
        const Eigen::Matrix<cd, Kk, 1> y = V.col(j).head(k) / wbar;
        append_pole(out, real ? cd(lam[j].real(), 0.0) : lam[j], real ? 1.0 : 2.0, F, y, beta[j]);
    }
}

// The model from a list of poles, with item residues R_rj = u_r(ψ_j) β_j, where the item rows
// u_r(ψ_j) are given by `item_rows` (m × nP).
PoleModel from_list(const PoleList& list, const Eigen::MatrixXcd& item_rows,
                    const Eigen::VectorXd& sqrt_mass, const char* method, const Point& x_p) {
    PoleModel pm;
    pm.method = method;
    pm.x_p = x_p;
    const Eigen::Index nP = static_cast<Eigen::Index>(list.size());
    pm.poles.resize(nP);
    pm.weights.resize(nP);
    pm.residues.resize(item_rows.rows(), nP);
    pm.first_order_error = Eigen::VectorXd::Constant(nP, -1.0);
    pm.states.resize(static_cast<std::size_t>(nP));
    pm.exact.assign(static_cast<std::size_t>(nP), false);
    pm.groups.assign(static_cast<std::size_t>(nP), -1);
    for (Eigen::Index j = 0; j < nP; ++j) {
        const std::size_t q = static_cast<std::size_t>(j);
        pm.poles[j] = list.poles[q];
        pm.weights[j] = list.weights[q];
        pm.residues.col(j) = item_rows.col(j) * list.betas[q];
        pm.states[q] = dominant_state(sqrt_mass, list.shapes[q]);
    }
    return pm;
}

}  // namespace

PoleModel exact_pole_model(const System& system, const Point& x_p) {
    const int m = system.n_equipment(), N = system.n_dof();
    const Eigen::VectorXd P = system.load_vector(x_p);
    // As in the exact propagator: undamped modes first, then the state (W η, η').
    const ModalResult modes = exact_modes(system);
    const Eigen::MatrixXd& Phi = modes.shapes;
    const Eigen::VectorXd& W = modes.frequencies;
    Eigen::MatrixXd As = Eigen::MatrixXd::Zero(2 * N, 2 * N);
    As.topRightCorner(N, N) = W.asDiagonal();
    As.bottomLeftCorner(N, N) = -Eigen::MatrixXd(W.asDiagonal());
    As.bottomRightCorner(N, N) = -(Phi.transpose() * system.C() * Phi);
    Eigen::EigenSolver<Eigen::MatrixXd> es(As);
    if (es.info() != Eigen::Success) {
        throw std::runtime_error("exact_pole_model: the eigen-solver did not converge");
    }
    const Eigen::MatrixXcd V = es.eigenvectors();
    const Eigen::VectorXcd lam = es.eigenvalues();
    const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(V);
    if (!(lu.rcond() > 1e-12)) {
        throw std::runtime_error("exact_pole_model: the state matrix is defective to working "
                                 "precision (rcond of its eigenvectors " +
                                 format_value(lu.rcond()) + ")");
    }
    Eigen::VectorXd Bs = Eigen::VectorXd::Zero(2 * N);
    Bs.tail(N) = Phi.transpose() * P;
    const Eigen::VectorXcd b = lu.solve(Bs.cast<cd>());
    Eigen::MatrixXcd shape =
        (Phi * W.cwiseInverse().asDiagonal()).cast<cd>() * V.topRows(N);  // u = Φ W⁻¹ (W η)
    const Eigen::VectorXd sqrt_mass = system.mass_diagonal().cwiseSqrt();
    // As in the exact propagator: each mode polished with its load factor
    // (ModePolish::polished_mode).
    detail::ModePolish polish(system);
    const Eigen::VectorXcd Pc = P.cast<cd>();
    PoleList list;
    for (Eigen::Index j = 0; j < 2 * N; ++j) {
        const bool real = lam[j].imag() == 0.0;
        if (!(lam[j].imag() > 0.0) && !real) continue;
        cd s = real ? cd(lam[j].real(), 0.0) : lam[j];
        auto y = shape.col(j);
        const cd beta = polish.polished_mode(s, y, Pc, b[j]);
        list.add(s, real ? 1.0 : 2.0, beta, N) = y;
    }
    Eigen::MatrixXcd rows(m, static_cast<Eigen::Index>(list.size()));
    for (Eigen::Index j = 0; j < rows.cols(); ++j) rows.col(j) = list.shapes[static_cast<std::size_t>(j)].head(m);
    PoleModel pm = from_list(list, rows, sqrt_mass, "exact", x_p);
    pm.undamped_frequencies = W;
    pm.first_order_error.setZero();
    pm.exact.assign(pm.exact.size(), true);
    SortBuffers sort_buffers;
    sort_model(pm, sort_buffers);
    return pm;
}

PoleModel first_order_pole_model(const System& system, const Point& x_p, double tuning_threshold,
                                 bool all_rows) {
    PoleModel out;
    first_order_pole_model(system, x_p, system.load_shapes(x_p), tuning_threshold, all_rows, out);
    return out;
}

namespace {

// The buffers of the first-order pole model, kept per thread from call to call
// (model_workspace()).
struct ModelWorkspace {
    ModalResult modes;
    std::vector<int> start, parent, owner, mode_state;
    Eigen::VectorXi support;
    Eigen::MatrixXd Y, Wt, Fg;
    Eigen::VectorXd load_factor, sqrt_mass;
    Eigen::ArrayXd k, c, beamK, beamC, Md, Cd, Kd, Mo, Co, Ko, lam;
    std::vector<double> mode_peak;
    detail::Groups ritz;
    std::vector<cd> poles;
    std::vector<double> weights;
    Eigen::MatrixXcd R;
    PoleList list;
    Eigen::VectorXcd y;
    SortBuffers sort;
};

// refine_poles skips the search from a seed on a root taken before from kTakenSeedItems items
// on: a search there costs an LU or two of A (K >= m), and the scan of the poles taken costs
// the paper's system (one item) 0.66 % more instructions taken from one item on
// (beamequip_profile env), where no seed sits on a taken root. Either way the pole finds no
// root of its own there.
constexpr int kTakenSeedItems = 6;

// The buffers of refine_poles.
struct RefineBuffers {
    Eigen::VectorXcd R;
    std::vector<cd> deflate, mates;    // roots divided out; those of the set S (second pass)
    std::vector<cd> taken;             // the roots of the poles exact so far
    std::vector<Eigen::Index> missed;  // the poles the first pass did not refine
    std::vector<char> in_set;          // the set S of the second pass
};

ModelWorkspace& model_workspace() { return detail::per_thread<ModelWorkspace>(); }

}  // namespace

void first_order_pole_model(const System& system, const Point& x_p, const Eigen::VectorXd& phip,
                            double tuning_threshold, bool all_rows, PoleModel& out) {
    const int m = system.n_equipment(), n = system.n_modes(), N = m + n;
    ModelWorkspace& ws = model_workspace();
    bool strong_coupling = false;
    detail::perturbation_modes_any_sign(system, tuning_threshold, ws.modes, true, &strong_coupling);
    const Eigen::MatrixXd& F = ws.modes.shapes;
    const auto Fi = F.topRows(m);
    const auto Fb = F.bottomRows(n);
    const Eigen::MatrixXd& phi = system.mode_shapes_at_items();
    // The beam entries of each mode that are not 0, ascending (support[start[j]..start[j+1])):
    // a beam mode outside every cluster has one (the items couple beam modes only at second
    // order), an item's mode all n. Every product over beam entries below runs over one
    // column's support: the terms it skips are exact zeros, so the sums are the dense ones.
    std::vector<int>& start = ws.start;
    start.resize(static_cast<std::size_t>(N) + 1);
    Eigen::VectorXi& support = ws.support;
    support.resize(static_cast<Eigen::Index>(N) * n);  // not initialized: written below
    int nnz = 0;
    int* entry = support.data();
    for (int j = 0; j < N; ++j) {
        start[static_cast<std::size_t>(j)] = nnz;
        const double* fj = Fb.col(j).data();
        for (int i = 0; i < n; ++i) {
            entry[nnz] = i;  // kept where the entry is not 0 (no branch per entry)
            nnz += fj[i] != 0.0;
        }
    }
    start[static_cast<std::size_t>(N)] = nnz;
    auto support_of = [&](Eigen::Index j, const int*& first, const int*& last) {
        first = support.data() + start[static_cast<std::size_t>(j)];
        last = support.data() + start[static_cast<std::size_t>(j) + 1];
    };
    // y(x_r) of every mode (m, N), and the load factor φ(x_p)ᵀ ψ_b of every mode (every entry
    // written below)
    Eigen::MatrixXd& Y = ws.Y;
    Y.resize(m, N);
    Eigen::VectorXd& load_factor = ws.load_factor;
    load_factor.resize(N);
    for (int j = 0; j < N; ++j) {
        const int *first, *last;
        support_of(j, first, last);
        const double* fj = Fb.col(j).data();
        double b = 0.0;
        for (const int* i = first; i != last; ++i) b += fj[*i] * phip[*i];
        load_factor[j] = b;
        for (int r = 0; r < m; ++r) {
            double y = 0.0;
            for (const int* i = first; i != last; ++i) y += phi(r, *i) * fj[*i];
            Y(r, j) = y;
        }
    }
    const auto mass = system.mass_diagonal().head(m).array();
    Eigen::ArrayXd &k = ws.k, &c = ws.c;
    k.resize(m);
    c.resize(m);
    for (int r = 0; r < m; ++r) {
        k[r] = system.equipment()[static_cast<std::size_t>(r)].stiffness();
        c[r] = system.equipment()[static_cast<std::size_t>(r)].damping();
    }
    const auto Om = system.beam_frequencies().array();
    Eigen::ArrayXd& beamK = ws.beamK;
    beamK = Om.square();
    Eigen::ArrayXd& beamC = ws.beamC;
    beamC = 2.0 * system.damping_ratios().array() * Om;
    Eigen::MatrixXd& Wt = ws.Wt;
    Wt = Fi - Y;  // w_rᵀ ψ = ψ_r − y(x_r)
    // Structured products of Eq. 1.6 (M̄ = diag(m, 1), K̄ = diag(0, Ω²) + Σ k_r w_r w_rᵀ,
    // C̄ = diag(0, 2ζΩ) + Σ c_r w_r w_rᵀ) of the `cols` mode pairs (a + j, b + j).
    auto prod = [&](Eigen::Index a, Eigen::Index b, double& Mab, double& Cab, double& Kab) {
        const double* fa = Fb.col(a).data();
        const double* fb = Fb.col(b).data();
        double mm = 0.0, kk = 0.0, cc = 0.0;
        const int *first, *last, *first_b, *last_b;
        support_of(a, first, last);
        support_of(b, first_b, last_b);
        if (last_b - first_b < last - first) {
            first = first_b;
            last = last_b;
        }
        for (const int* it = first; it != last; ++it) {
            const int i = *it;
            const double f = fa[i] * fb[i];
            mm += f;
            kk += beamK[i] * f;
            cc += beamC[i] * f;
        }
        for (int r = 0; r < m; ++r) {
            const double w = Wt(r, a) * Wt(r, b);
            mm += mass[r] * Fi(r, a) * Fi(r, b);
            kk += k[r] * w;
            cc += c[r] * w;
        }
        Mab = mm;
        Kab = kk;
        Cab = cc;
    };
    auto products = [&](Eigen::Index a, Eigen::Index b, Eigen::Index cols, Eigen::ArrayXd& Mab,
                        Eigen::ArrayXd& Cab, Eigen::ArrayXd& Kab) {
        Mab.resize(cols);
        Cab.resize(cols);
        Kab.resize(cols);
        for (Eigen::Index j = 0; j < cols; ++j) prod(a + j, b + j, Mab[j], Cab[j], Kab[j]);
    };
    // Rayleigh quotients; then the Ritz groups: consecutive modes (in the perturbation's
    // ascending order) whose coupling is not negligible against their eigenvalue gap, and
    // modes that share a participating state (the modes of one perturbation cluster: a tuned
    // pair, or items nearly in anti-phase, whose dark member the group's solve keeps honest)
    Eigen::ArrayXd &Md = ws.Md, &Cd = ws.Cd, &Kd = ws.Kd, &Mo = ws.Mo, &Co = ws.Co, &Ko = ws.Ko;
    products(0, 0, N, Md, Cd, Kd);
    Eigen::ArrayXd& lam = ws.lam;
    lam = Kd / Md;
    Eigen::VectorXd& sqrt_mass = ws.sqrt_mass;
    sqrt_mass = system.mass_diagonal().cwiseSqrt();
    std::vector<int>& parent = ws.parent;
    parent.resize(static_cast<std::size_t>(N));
    std::iota(parent.begin(), parent.end(), 0);
    if (N > 1) {
        products(0, 1, N - 1, Mo, Co, Ko);
        for (int q = 1; q < N; ++q) {
            const double lbar = 0.5 * (lam[q - 1] + lam[q]);
            const double coupling = std::abs(Ko[q - 1] - lbar * Mo[q - 1]) + std::sqrt(lbar) * std::abs(Co[q - 1]);
            // a coupling at round-off level (an item at a node, sin(i pi) != 0 in floating
            // point) leaves even equal frequencies independent
            const bool coupled = coupling > kGroupCoupling * std::abs(lam[q] - lam[q - 1]) &&
                                 coupling > 1e-12 * lbar;
            if (coupled) detail::unite(parent, q - 1, q);
        }
    }
    std::vector<int>& owner = ws.owner;  // state -> first mode it takes part in
    owner.assign(static_cast<std::size_t>(N), -1);
    // per mode: its largest |M̄^{1/2} ψ| entry and where it is (dominant_state), found once
    std::vector<double>& mode_peak = ws.mode_peak;
    mode_peak.resize(static_cast<std::size_t>(N));
    std::vector<int>& mode_state = ws.mode_state;
    mode_state.resize(static_cast<std::size_t>(N));
    for (int j = 0; j < N; ++j) {
        // the entries of the mode that are not 0, in ascending order: its m item entries, then
        // its beam support (the first largest entry wins, as in dominant_state)
        const double* fj = F.col(j).data();
        const int *first, *last;
        support_of(j, first, last);
        auto for_entries = [&](auto&& f) {
            for (int p = 0; p < m; ++p) f(p);
            for (const int* i = first; i != last; ++i) f(m + *i);
        };
        double peak = -1.0;
        int at = 0;
        for_entries([&](int p) {
            const double v = sqrt_mass[p] * std::abs(fj[p]);
            if (v > peak) {
                peak = v;
                at = p;
            }
        });
        if (!(peak > 0.0)) {  // no entry that is not 0: as the dense scan, state 0
            peak = 0.0;
            at = 0;
        }
        mode_peak[static_cast<std::size_t>(j)] = peak;
        mode_state[static_cast<std::size_t>(j)] = at;
        for_entries([&](int p) {
            if (!(sqrt_mass[p] * std::abs(fj[p]) >= kParticipation * peak)) return;
            if (owner[static_cast<std::size_t>(p)] < 0) {
                owner[static_cast<std::size_t>(p)] = j;
            } else {
                detail::unite(parent, owner[static_cast<std::size_t>(p)], j);
            }
        });
    }
    detail::Groups& ritz = ws.ritz;
    detail::groups_of(parent, ritz);

    out.method = "perturbation";
    out.strong_coupling = strong_coupling;
    out.x_p = x_p;
    std::vector<cd>& poles = ws.poles;
    std::vector<double>& weights = ws.weights;
    std::vector<int>& states = out.states;  // written in place
    std::vector<int>& groups = out.groups;
    poles.clear();
    weights.clear();
    states.clear();
    groups.clear();
    int group = -1;  // the Ritz group of the poles pushed (-1: a single mode)
    poles.reserve(static_cast<std::size_t>(N));
    weights.reserve(static_cast<std::size_t>(N));
    states.reserve(static_cast<std::size_t>(N));
    groups.reserve(static_cast<std::size_t>(N));
    Eigen::MatrixXcd& R = ws.R;  // residues (item rows, and beam rows if asked)
    R.resize(all_rows ? N : m, N);
    auto push = [&](cd s, double w, int state) {
        const Eigen::Index j = static_cast<Eigen::Index>(poles.size());
        if (j >= R.cols()) R.conservativeResize(Eigen::NoChange, 2 * R.cols());
        poles.push_back(s);
        weights.push_back(w);
        states.push_back(state);
        groups.push_back(group);
        return j;
    };
    // Item rows of a mode with beam rows ψ_b at the pole s. An item follows the beam by its
    // own equation, u_r = κ_r y(x_r)/(m_r s² + κ_r), κ = k + c s, exact for the given beam rows
    // and pole. This carries the response of one item through another item's mode (zero at
    // first order, where items couple only through the beam) to the next order, also when the
    // two are close in frequency. An item that takes part in the mode (|√m_r ψ_r| at least
    // kParticipation of the mode's largest entry) and is near resonance with it
    // (|m_r s² + κ_r| < kResonant |κ_r|) keeps its cluster row: there the small denominator
    // would magnify the first-order pole's error. So does an item resonant to round-off.
    auto item_row = [&](int r, cd s, cd psi_r, cd y_r, double peak) {
        const cd kap = k[r] + c[r] * s, den = mass[r] * s * s + kap;
        const double near = std::sqrt(std::norm(den) / std::norm(kap));  // |den| / |kap|
        const bool participant =
            std::sqrt(mass[r] * std::norm(psi_r)) >= kParticipation * peak;
        if ((participant && near < kResonant) || near <= 1e-12) return psi_r;
        return kap * y_r * (std::conj(den) / std::norm(den));  // den != 0 here
    };
    // the largest |M̄^{1/2} ψ| entry of a mode
    auto peak_of = [&](const auto& psi) {
        return (sqrt_mass.array() * psi.array().abs2().sqrt()).maxCoeff();
    };
    PoleList& list = ws.list;  // a group's poles
    Eigen::VectorXcd& y = ws.y;  // y(x_r) of a group's mode
    y.resize(m);
    for (int g = 0; g < ritz.count(); ++g) {
        const int kg = ritz.size_of(g);
        const int* members = ritz.of(g);
        group = kg == 1 ? -1 : g;
        if (kg == 1) {
            // a single mode: the closed form of M s² + C s + K = 0
            const int j = members[0];
            const double bj = load_factor[j];
            const double disc = Cd[j] * Cd[j] - 4.0 * Md[j] * Kd[j];
            const int state = mode_state[static_cast<std::size_t>(j)];
            auto fill = [&](Eigen::Index col, cd s, cd beta) {
                const double peak = mode_peak[static_cast<std::size_t>(j)];
                for (int r = 0; r < m; ++r) R(r, col) = item_row(r, s, Fi(r, j), Y(r, j), peak) * beta;
                if (all_rows) R.col(col).tail(n) = Fb.col(j).cast<cd>() * beta;
            };
            if (disc < 0.0) {
                const cd s(-Cd[j] / (2.0 * Md[j]), std::sqrt(-disc) / (2.0 * Md[j]));
                fill(push(s, 2.0, state), s, single_mode_beta(bj, Md[j], s));
            } else {
                const double q = std::sqrt(disc);
                const double s1 = (-Cd[j] + q) / (2.0 * Md[j]), s2 = (-Cd[j] - q) / (2.0 * Md[j]);
                if (s1 == s2) critical_mode(system, state);
                fill(push(s1, 1.0, state), s1, bj / (Md[j] * (s1 - s2)));
                fill(push(s2, 1.0, state), s2, bj / (Md[j] * (s2 - s1)));
            }
            continue;
        }
        // a group: the damped Rayleigh–Ritz block (Φ_gᵀ M̄ Φ_g, Φ_gᵀ C̄ Φ_g, Φ_gᵀ K̄ Φ_g)
        list.clear();
        auto solve_block = [&](auto kind) {
            constexpr int Kk = decltype(kind)::value;
            Eigen::Matrix<double, Kk, Kk> Mg(kg, kg), Cg(kg, kg), Kg(kg, kg);
            Eigen::MatrixXd& Fg = ws.Fg;
            Fg.resize(N, kg);
            Eigen::Matrix<double, Kk, 1> bg(kg);
            for (int a = 0; a < kg; ++a) {
                const int ja = members[a];
                Fg.col(a) = F.col(ja);
                bg[a] = load_factor[ja];
                for (int b = a; b < kg; ++b) {
                    prod(ja, members[b], Mg(a, b), Cg(a, b), Kg(a, b));
                    Mg(b, a) = Mg(a, b);
                    Cg(b, a) = Cg(a, b);
                    Kg(b, a) = Kg(a, b);
                }
            }
            block_poles<Kk>(Mg, Cg, Kg, bg, Fg, list);
        };
        if (kg == 2) {
            solve_block(std::integral_constant<int, 2>{});
        } else {
            solve_block(std::integral_constant<int, Eigen::Dynamic>{});
        }
        for (std::size_t q = 0; q < list.size(); ++q) {
            const Eigen::VectorXcd& psi = list.shapes[q];
            const cd s = list.poles[q];
            const Eigen::Index col = push(s, list.weights[q], dominant_state(sqrt_mass, psi));
            for (int r = 0; r < m; ++r) {  // y(x_r) of the mode, phi real
                double re = 0.0, im = 0.0;
                for (int i = 0; i < n; ++i) {
                    re += phi(r, i) * psi[m + i].real();
                    im += phi(r, i) * psi[m + i].imag();
                }
                y[r] = cd(re, im);
            }
            const double peak = peak_of(psi);
            for (int r = 0; r < m; ++r) R(r, col) = item_row(r, s, psi[r], y[r], peak) * list.betas[q];
            if (all_rows) R.col(col).tail(n) = psi.tail(n) * list.betas[q];
        }
    }
    const Eigen::Index nP = static_cast<Eigen::Index>(poles.size());
    out.poles = Eigen::Map<const Eigen::VectorXcd>(poles.data(), nP);
    out.weights = Eigen::Map<const Eigen::VectorXd>(weights.data(), nP);
    out.residues = R.topLeftCorner(m, nP);
    if (all_rows) {
        out.all_residues = R.leftCols(nP);
    } else {
        out.all_residues.resize(0, 0);
    }
    // a group's double pole (its block damped exactly critically) has no residue either: the
    // item rows, which the estimate uses, are checked (an m × nP block, not the N × nP one)
    if (!out.residues.allFinite()) {
        fail("damping",
             "such that no pole of the first-order model is double (it has no "
             "residue; the exact model splits it)",
             "a double pole");
    }
    out.first_order_error = Eigen::VectorXd::Constant(nP, -1.0);
    out.exact.assign(static_cast<std::size_t>(nP), false);
    out.undamped_frequencies = lam.sqrt().matrix();
    std::sort(out.undamped_frequencies.data(),
              out.undamped_frequencies.data() + out.undamped_frequencies.size());
    sort_model(out, ws.sort);
}

bool refine_poles(detail::Characteristic& ch, PoleModel& model,
                  const std::vector<Eigen::Index>& which) {
    // kept per thread, so that a repeated refinement allocates nothing
    RefineBuffers& buf = detail::per_thread<RefineBuffers>();
    Eigen::VectorXcd& R = buf.R;
    std::vector<cd>& deflate = buf.deflate;
    std::vector<Eigen::Index>& missed = buf.missed;
    missed.clear();
    const Eigen::Index nP = model.size();
    // the roots taken, gathered at the first search (most calls search none)
    std::vector<cd>& taken = buf.taken;
    bool gathered = false;
    const bool skip_taken_seeds = ch.n_items() >= kTakenSeedItems;
    // Pole j's root: a root of its kind (real for a real pole, not real for a complex one)
    // nearer to the seed than `radius` that no other pole has taken, with the roots `mates`
    // divided out (where the search lands on another's root or on one of the other kind, that
    // too, and the search repeated, up to `attempts` searches). Stored, true if found. (A first
    // search without the mates divided out, on root()'s faster paths, was tried: where the
    // mates are close it can step out of the radius, and roots were missed.)
    std::vector<cd>& mates = buf.mates;
    mates.clear();  // the first pass divides none out
    auto refine = [&](Eigen::Index j, double radius, int attempts) {
        const cd seed = model.poles[j];
        cd s;
        bool ok = false, lower = false;
        // a seed on a root another pole took (to kSameRoot: identical items at one point, whose
        // relative modes share the item's pole): the search would end on that root, and the
        // next, with it divided out, finds none (Characteristic::det_root)
        if (skip_taken_seeds) {
            if (!gathered) {
                taken.clear();
                taken.reserve(static_cast<std::size_t>(nP));  // the refined ones join it
                for (Eigen::Index q = 0; q < nP; ++q) {
                    if (model.exact[static_cast<std::size_t>(q)]) taken.push_back(model.poles[q]);
                }
                gathered = true;
            }
            for (const cd& t : taken) {
                if (std::norm(t - seed) <= kSameRoot * kSameRoot * std::norm(seed)) return false;
            }
        }
        deflate = mates;
        for (int attempt = 0; attempt < attempts && !ok; ++attempt) {
            if (!ch.root(seed, deflate, radius, s)) break;
            // and a root of the pole's kind: a complex pole (weight 2) stands for the pair s, s̄,
            // which is no pair where s is real (s and s̄ one root by kSameRoot: an item damped
            // near critically, its first-order pair complex where its exact roots are two real
            // ones); a real pole's root is real
            const bool real_root =
                4.0 * s.imag() * s.imag() <= kSameRoot * kSameRoot * std::norm(s);
            ok = std::norm(s - seed) < radius * radius && real_root == (model.weights[j] == 1.0);
            // a complex root below the axis is the other member of the pair s̄ (Im > 0, as
            // every complex pole of a model), which another pole may have taken
            lower = !real_root && s.imag() < 0.0;
            const cd pair = lower ? std::conj(s) : s;
            for (Eigen::Index q = 0; q < nP && ok; ++q) {
                if (q == j || !model.exact[static_cast<std::size_t>(q)]) continue;
                if (std::norm(model.poles[q] - pair) <= kSameRoot * kSameRoot * std::norm(s))
                    ok = false;
            }
            if (!ok) deflate.push_back(s);  // not this pole's: divide it out and retry
        }
        if (!ok) return false;
        ch.residues(R);
        // a root where the characteristic's derivative vanishes (a double root: a mode damped
        // exactly critically, a pair at its exceptional point) has no finite residue
        if (!R.allFinite()) return false;
        if (model.weights[j] == 1.0) {  // a real root: its round-off off the axis dropped
            s = cd(s.real(), 0.0);
            R = R.real().cast<cd>();
        } else if (lower) {  // the pair by its member above the axis (R(s̄) = conj R(s))
            s = std::conj(s);
            R = R.conjugate().eval();
        }
        model.residues.col(j) = R;
        model.first_order_error[j] = std::sqrt(std::norm(s - seed) / std::norm(s));
        model.poles[j] = s;
        model.exact[static_cast<std::size_t>(j)] = true;
        if (gathered) taken.push_back(s);
        return true;
    };
    // The root belongs to this seed when it is nearer to it than half the distance to any
    // other pole of the model (their roots lie near their own seeds); Newton's steps are kept
    // within that radius. |z| as sqrt(|z|²) here and below: the value of std::abs without its
    // hypot call.
    auto own_disc = [&](Eigen::Index j) {
        const cd seed = model.poles[j];
        double gap2 = HUGE_VAL;  // the squared distance to the nearest other pole
        for (Eigen::Index q = 0; q < nP; ++q) {
            if (q != j) gap2 = std::min(gap2, std::norm(model.poles[q] - seed));
        }
        if (refine(j, std::min(0.5 * std::sqrt(gap2), 0.5 * std::sqrt(std::norm(seed))), 3)) return;
        missed.push_back(j);
    };
    for (Eigen::Index j : which) {
        if (!model.exact[static_cast<std::size_t>(j)]) own_disc(j);
    }
    // The poles of a Ritz group couple beyond their spacing (two nearly repeated modes of a
    // structure that one item couples), so a member's first-order error can exceed half the
    // distance to a group-mate, and its root lie nearer to the mate's seed; where the
    // grouping left out a pole that couples as strongly, the same holds across groups. The
    // roots of such a set S of poles still lie near S, away from the poles outside it. So
    // where a pole found no root above, S starts as its group (or the pole alone) and grows
    // by the group of the nearest pole outside it (up to kRefineRegions times). S's poles not
    // yet exact and not yet tried take their own discs first (as a refinement of every pole
    // would have); then every pole of S still not exact (the missed one first, the others in
    // order) takes any root nearer to its seed than half the distance to the nearest pole
    // outside S, with the roots that poles of S have taken divided out. S's roots go to S's
    // poles one each, and a pole outside S keeps its own disc (of at most half its distance
    // to any pole of S), as the poles went to their roots one each before.
    if (missed.empty()) return true;
    bool all = true;
    std::vector<char>& in_set = buf.in_set;
    in_set.assign(static_cast<std::size_t>(nP), 0);
    auto group_of = [&](Eigen::Index q) { return model.groups[static_cast<std::size_t>(q)]; };
    auto add_group = [&](Eigen::Index q) {  // q and its Ritz group into S
        in_set[static_cast<std::size_t>(q)] = 1;
        if (group_of(q) < 0) return;
        for (Eigen::Index p = 0; p < nP; ++p) {
            if (group_of(p) == group_of(q)) in_set[static_cast<std::size_t>(p)] = 1;
        }
    };
    for (std::size_t k = 0; k < missed.size(); ++k) {  // own_disc below may add to missed
        const Eigen::Index j = missed[k];
        if (model.exact[static_cast<std::size_t>(j)]) continue;  // taken in an earlier set
        std::fill(in_set.begin(), in_set.end(), 0);
        add_group(j);
        bool found = false;
        for (int region = 0; region < kRefineRegions && !found; ++region) {
            // S grows by the group of the nearest pole outside it (a pole alone is the first
            // pass's set: it grows at once)
            if (region > 0 || group_of(j) < 0) {
                Eigen::Index nearest = -1;
                double d2 = HUGE_VAL;
                for (Eigen::Index q = 0; q < nP; ++q) {
                    if (in_set[static_cast<std::size_t>(q)]) continue;
                    const double e2 = std::norm(model.poles[q] - model.poles[j]);
                    if (e2 < d2) {
                        d2 = e2;
                        nearest = q;
                    }
                }
                if (nearest < 0) break;  // S is every pole: no larger set
                add_group(nearest);
            }
            // S's other poles first by their own discs (as a refinement of them all would
            // take them), so that the larger radius below goes only to the poles that need it
            for (Eigen::Index q = 0; q < nP; ++q) {
                if (in_set[static_cast<std::size_t>(q)] &&
                    !model.exact[static_cast<std::size_t>(q)] &&
                    std::find(missed.begin(), missed.end(), q) == missed.end())
                    own_disc(q);
            }
            int members = 0;
            for (char c : in_set) members += c;
            found = true;
            for (Eigen::Index step = -1; step < nP && found; ++step) {
                const Eigen::Index p = step < 0 ? j : step;
                if (!in_set[static_cast<std::size_t>(p)] ||
                    model.exact[static_cast<std::size_t>(p)])
                    continue;
                const cd seed = model.poles[p];
                double gap2 = HUGE_VAL;  // the squared distance to the nearest pole outside S
                mates.clear();
                for (Eigen::Index q = 0; q < nP; ++q) {
                    if (q == p) continue;
                    if (!in_set[static_cast<std::size_t>(q)]) {
                        gap2 = std::min(gap2, std::norm(model.poles[q] - seed));
                    } else if (model.exact[static_cast<std::size_t>(q)]) {
                        mates.push_back(model.poles[q]);
                    }
                }
                found = refine(p, std::min(0.5 * std::sqrt(gap2), 0.5 * std::sqrt(std::norm(seed))),
                               2 + members);
                mates.clear();
            }
        }
        if (!found) all = false;
    }
    return all;
}

bool refine_poles(const System& system, PoleModel& model, const std::vector<Eigen::Index>& which) {
    detail::Characteristic ch(system, model.x_p);
    return refine_poles(ch, model, which);
}

}  // namespace beamequip
