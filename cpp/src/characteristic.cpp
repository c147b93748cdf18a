#include "characteristic.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "beamequip/constants.hpp"

namespace beamequip::detail {

namespace {

using cd = std::complex<double>;

// The beam modes whose poles lie within kKeptRadius |s| of s, and within kKeptSteps of a root
// search's max_step, are kept as unknowns of A(s) (near()), clearing the near poles of G from
// det A. A search takes a root only within max_step of its seed, so a beam pole left out lies at
// least seven steps from any root taken (and undamped_root gives up kLostSteps out, five steps
// inside the radius); the radius sets K = |L| + m, and the LU of each step costs O(K³). The quarter of |s| alone keeps every
// mode of a dense spectrum within it: a hundred at |s| = 30 ω₁ for the 400 modes of a modal
// structure whose modes are spread over [ω₁, 60 ω₁] (docs/performance.md, "Dense spectra").
constexpr double kKeptRadius = 0.25;
constexpr double kKeptSteps = 8.0;

// frozen_root: at most kFrozenSteps steps; where a change of the null vector is more than
// kFrozenRate of the one before, the shift is too far from the root and A is factored again at
// the current s (at most kFrozenFactorizations times in all; eigen_root factors at every step).
// Converged once a step is below kRootAccuracy |s| and the null vector's direction changes by
// at most kFrozenNull (the round-off of inverse iteration itself: an error of the residues of that
// order).
constexpr int kFrozenSteps = 24;
constexpr double kFrozenRate = 0.25;
constexpr double kFrozenNull = 1e-13;
constexpr int kFrozenFactorizations = 3;
// frozen_root is taken from kFrozenItems items on. A step of eigen_root costs O(m²n + K³) (A
// and its LU), one of frozen_root O(mn + K²), but frozen_root takes a step or two more: on
// the C++ benchmark's systems (bench_systems.hpp) the instructions of a call changed by +3.9 %
// (m = 3), −0.6 % (5), −3.4 % (6), −5.9 % (7) and −17.9 % (10) with it taken from m = 1.
constexpr int kFrozenItems = 6;
// frozen_root's shift is the block of factor_block() where the items left out of it couple to
// one another by at most kBlockCoupling (the trace bound on the norm of their scaled coupling
// G_ff; its off-diagonal part, which the block leaves out, is at most twice that): the rate of
// the residual iteration in their rows, at most 0.2, stays below kFrozenRate.
constexpr double kBlockCoupling = 0.1;
// factor_block() is tried from kBlockItems items on: below that the LU of A is cheap and its
// exact shift converges in fewer steps. On the C++ benchmark's systems (bench_systems.hpp;
// instructions of a call, beamequip_profile), the block from 6 items on changed them by +7.8 %
// (band family, m = 8), −1.5 % (10), +9.7 % (grid family, m = 8), +6.3 % (10); from 12 on, by
// −7.6 % (band, m = 12), −20 % (16), −49 % (32), −76 % (64) and −11 % (grid, m = 16), the
// window's undamped roots still by their own LU (kUndampedBlockItems).
constexpr int kBlockItems = 12;
// undamped_root takes frozen_root with the damping zeroed (complex arithmetic, the block shift)
// from kUndampedBlockItems items on; its own real iteration is the cheaper below that (band
// family: +1.7 % at m = 12 with it from twelve items on; −0.7 % at 16, −6.8 % at 32, −13 % at
// 64).
constexpr int kUndampedBlockItems = 16;
// undamped_root gives up on a search whose iterate is kLostSteps steps of max_step from its
// seed: a root there is no longer the seed's (its caller takes only a root within max_step),
// and coming back would take two full steps more. Nearly repeated modes of a structure by modal
// data sent Newton away for all its 50 steps on each path, an LU (and K solves) each.
constexpr double kLostSteps = 3.0;

// 1/D_i and d(1/D_i)/ds = −D_i' (1/D_i)² of n beam modes at s, in real arithmetic
// (D = s² + c1 s + Ω², D' = 2s + c1): re, im of the one into (wre, wim), of the other into
// (pre, pim). The arrays do not overlap (restrict), so that the loop is vectorized.
// (Inlined into weights(), itself inlined where it is called: as a call of its own it costs the
// refinement of the paper's system 1 % more instructions.)
[[gnu::always_inline]] inline void inverse_d(int n, const double* __restrict c1,
                                             const double* __restrict Om2, cd s,
                                             double* __restrict wre, double* __restrict wim,
                                             double* __restrict pre, double* __restrict pim) {
    const double sre = s.real(), sim = s.imag();
    const double s2re = sre * sre - sim * sim, s2im = 2.0 * sre * sim;
    for (int i = 0; i < n; ++i) {
        const double dre = s2re + c1[i] * sre + Om2[i], dim = s2im + c1[i] * sim;
        const double id2 = 1.0 / (dre * dre + dim * dim);
        const double ar = dre * id2, ai = -dim * id2;             // 1/D
        const double qr = ar * ar - ai * ai, qi = 2.0 * ar * ai;  // 1/D²
        const double er = 2.0 * sre + c1[i], ei = 2.0 * sim;      // D'
        wre[i] = ar;
        wim[i] = ai;
        pre[i] = -(er * qr - ei * qi);
        pim[i] = -(er * qi + ei * qr);
    }
}

// The same at s = iω with every damping zero: 1/D_i = 1/(Ω_i² − ω²) into g, its ω-derivative
// 2ω/D_i² into gp (not written where gp is null: the root count needs no derivative).
void inverse_d_undamped(int n, const double* __restrict Om2, double w, double* __restrict g,
                        double* __restrict gp) {
    const double w2 = w * w;
    if (!gp) {
        for (int i = 0; i < n; ++i) g[i] = 1.0 / (Om2[i] - w2);
        return;
    }
    for (int i = 0; i < n; ++i) {
        const double id = 1.0 / (Om2[i] - w2);
        g[i] = id;
        gp[i] = 2.0 * w * id * id;
    }
}

// A, and A' where asked, K x K and zero (Reusable: no allocation within the largest K so far)
template <class Mat>
void reset(Mat& A, Mat& Ap, Eigen::Index K, bool derivative) {
    A.resize(K, K);
    A.setZero();
    if (derivative) {
        Ap.resize(K, K);
        Ap.setZero();
    }
}

// When a Newton iteration on s has converged. `step2` is |delta|² of the step just taken, s2
// the |s|² it reached, `prev2` |delta|² of the step before it (0 if none, or if it was
// clipped), and `clipped` whether this one was. A step of relative size 1e-10 leaves an error
// of the order of its square, far below the round-off of s. Earlier, once Newton is quadratic
// near a simple root (e_{k+1} ~ C e_k², the steps being the errors, C ~ |delta_k|/|delta_{k-1}|²),
// the error left after delta_k is ~ |delta_k|³/|delta_{k-1}|²: below kRootAccuracy |s| the step
// that would measure it is not taken (the contraction condition keeps the estimate in the quadratic
// regime).
bool converged(double step2, double prev2, bool clipped, double s2) {
    if (step2 <= 1e-20 * s2) return true;
    if (clipped || !(prev2 > 0.0) || step2 > 1e-4 * prev2) return false;
    const double r = step2 / s2, r1 = prev2 / s2;  // relative, squared
    return r * r * r <= kRootAccuracy * kRootAccuracy * r1 * r1;
}

// One Newton step of every loop below, real (on ω) or complex (on s): `delta` cut to
// `max_step` (a longer step would leave the seed's own root for a neighbour's), x += delta,
// prev2 carried to the next step (0 after a cut one). True when the iteration has converged.
template <class T>
bool newton_step(T& x, T delta, double max_step, double& prev2) {
    const double len = std::sqrt(std::norm(delta));
    const bool clipped = len > max_step;
    if (clipped) delta *= max_step / len;
    x += delta;
    const double step2 = std::norm(delta);
    const bool done = converged(step2, prev2, clipped, std::norm(x));
    prev2 = clipped ? 0.0 : step2;
    return done;
}

// (det A)'/det A = tr(A⁻¹A') of a 1 x 1 or 2 x 2 symmetric A (column-major a, its derivative
// ap) in closed form: a'/a, or (a₀₀'a₁₁ + a₀₀a₁₁' − 2a₁₀a₁₀')/(a₀₀a₁₁ − a₁₀²). False where
// det A is exactly zero (A singular: its s is a root), as the LU's zero pivot was.
template <class Scalar>
bool small_log_det_derivative(int K, const Scalar* a, const Scalar* ap, Scalar& g) {
    if (K == 1) {
        if (a[0] == Scalar(0)) return false;
        g = ap[0] * inv(a[0]);
        return true;
    }
    const Scalar det = mul(a[0], a[3]) - mul(a[1], a[1]);
    if (det == Scalar(0)) return false;
    g = (mul(ap[0], a[3]) + mul(a[0], ap[3]) - 2.0 * mul(a[1], ap[1])) * inv(det);
    return true;
}

// s within kSameRoot |s| of one of `roots`
bool on_a_root(cd s, const std::vector<cd>& roots) {
    for (const cd& d : roots) {
        if (std::norm(s - d) <= kSameRoot * kSameRoot * std::norm(s)) return true;
    }
    return false;
}

}  // namespace

template <class Scalar>
bool SmallLUOf<Scalar>::factor(const Matrix& A) {
    K = static_cast<int>(A.rows());
    lu.resize(K, K);
    lu.map() = A.map();
    piv.resize(static_cast<std::size_t>(K));
    // column-major: the updates run down the contiguous columns; every entry gets the same
    // operations in the same order (c ascending) as in the row-wise loop
    Scalar* a = lu.data();
    const auto at = [a, K = K](int r, int c) -> Scalar& {
        return a[static_cast<std::size_t>(c) * K + r];
    };
    for (int c = 0; c < K; ++c) {
        int p = c;
        double best = std::norm(at(c, c));
        for (int r = c + 1; r < K; ++r) {
            const double v = std::norm(at(r, c));
            if (v > best) {
                best = v;
                p = r;
            }
        }
        piv[static_cast<std::size_t>(c)] = p;
        if (!(best > 0.0) || !std::isfinite(best)) return false;
        if (p != c) {
            for (int q = 0; q < K; ++q) std::swap(at(p, q), at(c, q));
        }
        const Scalar d = inv(at(c, c));
        Scalar* col = &at(0, c);
        for (int r = c + 1; r < K; ++r) col[r] = mul(col[r], d);
        for (int q = c + 1; q < K; ++q) {
            Scalar* dst = &at(0, q);
            const Scalar u = dst[c];
            for (int r = c + 1; r < K; ++r) dst[r] -= mul(col[r], u);
        }
    }
    return true;
}

template <class Scalar>
void SmallLUOf<Scalar>::solve(Scalar* x) const {
    for (int c = 0; c < K; ++c) {
        const int p = piv[static_cast<std::size_t>(c)];
        if (p != c) std::swap(x[c], x[p]);
    }
    const Scalar* a = lu.data();
    // forward, by columns: x[r] still takes its updates in ascending q
    for (int q = 0; q + 1 < K; ++q) {
        const Scalar* col = a + static_cast<std::size_t>(q) * K;
        const Scalar xq = x[q];
        for (int r = q + 1; r < K; ++r) x[r] -= mul(col[r], xq);
    }
    for (int r = K - 1; r >= 0; --r) {
        for (int q = r + 1; q < K; ++q) x[r] -= mul(a[static_cast<std::size_t>(q) * K + r], x[q]);
        x[r] = mul(x[r], inv(a[static_cast<std::size_t>(r) * K + r]));
    }
}

template struct SmallLUOf<std::complex<double>>;
template struct SmallLUOf<double>;

Characteristic::Characteristic(const System& system, const Point& x_p)
    : Characteristic(system, system.load_shapes(x_p)) {}

Characteristic::Characteristic(const System& system, const Eigen::VectorXd& phi_p) {
    assign(system, phi_p);
}

void Characteristic::assign(const System& system, const Eigen::VectorXd& phi_p) {
    m_m = system.n_equipment();
    m_n = system.n_modes();
    m_L.clear();  // set_poles() clears the flags of every mode
    m_root = 0.0;
    m_block_roots = 0;
    m_Om = system.beam_frequencies().array();
    m_Om2 = m_Om.square();
    m_zeta = system.damping_ratios().array();
    m_c1 = 2.0 * m_zeta * m_Om;
    m_no_damping_n = Eigen::ArrayXd::Zero(m_n);
    m_no_damping_m = Eigen::ArrayXd::Zero(m_m);
    m_phi = system.mode_shapes_at_items();
    m_phip = phi_p.array();
    m_mass = system.mass_diagonal().head(m_m).array();
    m_k.resize(m_m);
    m_c.resize(m_m);
    for (int r = 0; r < m_m; ++r) {
        m_k[r] = system.equipment()[static_cast<std::size_t>(r)].stiffness();
        m_c[r] = system.equipment()[static_cast<std::size_t>(r)].damping();
    }
    set_poles();
}

void Characteristic::set_poles() {
    m_w.assign(4 * static_cast<std::size_t>(m_n), 0.0);
    m_y.assign(2 * static_cast<std::size_t>(m_n), 0.0);
    m_si.resize(static_cast<std::size_t>(m_n));
    for (int i = 0; i < m_n; ++i) {
        const double z = m_zeta[i], Om = m_Om[i];
        m_si[static_cast<std::size_t>(i)] =
            z < 1.0 ? cd(-z * Om, Om * std::sqrt(1.0 - z * z)) : cd(-z * Om, 0.0);
    }
}

const std::vector<int>& Characteristic::near(cd s, double max_step) {
    keep_near(s, false, max_step);
    return m_L;
}

void Characteristic::keep_near(cd s, bool undamped, double max_step) {
    m_L.clear();
    double radius2 = kKeptRadius * kKeptRadius * std::norm(s);
    if (max_step > 0.0) radius2 = std::min(radius2, kKeptSteps * kKeptSteps * max_step * max_step);
    for (int i = 0; i < m_n; ++i) {
        const cd si = undamped ? cd(0.0, m_Om[i]) : m_si[static_cast<std::size_t>(i)];
        if (std::norm(si - s) < radius2) m_L.push_back(i);
    }
}

[[gnu::always_inline]] inline void Characteristic::weights(cd s) {
    const int m = m_m, nl = static_cast<int>(m_L.size()), K = nl + m;
    // 1/D_i and d(1/D_i)/ds = −D_i' (1/D_i)² of every beam mode not kept, in one pass of real
    // arithmetic (D = s² + c1 s + Ω², D' = 2s + c1)
    const cd s2 = s * s;
    double* wre = m_w.data();
    double* wim = wre + m_n;
    double* pre = wim + m_n;
    double* pim = pre + m_n;
    inverse_d(m_n, m_c1.data(), m_Om2.data(), s, wre, wim, pre, pim);
    // the kept modes are unknowns of A, not part of G: zeroed after the loop, which then has
    // no branch (a kept D_i may be 0 at s, its entries inf or NaN till here)
    for (int i : m_L) wre[i] = wim[i] = pre[i] = pim[i] = 0.0;
    m_diag.resize(K);
    m_diag_p.resize(K);
    for (int a = 0; a < nl; ++a) {
        const int i = m_L[static_cast<std::size_t>(a)];
        m_diag[a] = -(s2 + m_c1[i] * s + m_Om2[i]);
        m_diag_p[a] = -(2.0 * s + m_c1[i]);
    }
    for (int r = 0; r < m; ++r) {
        const cd ik = inv(m_k[r] + m_c[r] * s), is2 = inv(s2) / m_mass[r];
        m_diag[nl + r] = ik + is2;
        m_diag_p[nl + r] = -m_c[r] * ik * ik - 2.0 * is2 * inv(s);
    }
}

std::complex<double> Characteristic::apply(const cd* v, cd* out) const {
    const int m = m_m, nl = static_cast<int>(m_L.size()), n = m_n;
    const cd form = form_and_project(v);
    // z_i = y_i / D_i in place (the kept modes' 1/D_i being 0)
    const double* __restrict wre = m_w.data();
    const double* __restrict wim = wre + n;
    double* __restrict yr = m_y.data();
    double* __restrict yi = yr + n;
    for (int i = 0; i < n; ++i) {
        const double a = yr[i], b = yi[i];
        yr[i] = a * wre[i] - b * wim[i];
        yi[i] = a * wim[i] + b * wre[i];
    }
    // A v: the kept modes' rows, then the items' (G v = Σ_i φ_i z_i, and the coupling to L)
    for (int a = 0; a < nl; ++a) {
        const int i = m_L[static_cast<std::size_t>(a)];
        cd acc = mul(m_diag[a], v[a]);
        for (int r = 0; r < m; ++r) acc += m_phi(r, i) * v[nl + r];
        out[a] = acc;
    }
    for (int r = 0; r < m; ++r) {
        const double* __restrict pr = m_phi.row(r).data();
        double gr = 0.0, gi = 0.0;
        for (int i = 0; i < n; ++i) {
            gr += pr[i] * yr[i];
            gi += pr[i] * yi[i];
        }
        cd acc = mul(m_diag[nl + r], v[nl + r]) + cd(gr, gi);
        for (int a = 0; a < nl; ++a) acc += pr[m_L[static_cast<std::size_t>(a)]] * v[a];
        out[nl + r] = acc;
    }
    return form;
}

[[gnu::always_inline]] inline void Characteristic::load_column() {
    const int m = m_m, nl = static_cast<int>(m_L.size());
    const double* wre = m_w.data();
    const double* wim = wre + m_n;
    m_b.resize(nl + m);
    for (int a = 0; a < nl; ++a) m_b[a] = -m_phip[m_L[static_cast<std::size_t>(a)]];
    for (int r = 0; r < m; ++r) {
        const double* pr = m_phi.row(r).data();  // row-major: the modes of item r contiguous
        double br = 0.0, bi = 0.0;
        for (int i = 0; i < m_n; ++i) {
            const double f = pr[i] * m_phip[i];
            br += f * wre[i];
            bi += f * wim[i];
        }
        m_b[nl + r] = -cd(br, bi);
    }
}

void Characteristic::eval(cd s, bool derivative) {
    const int m = m_m, nl = static_cast<int>(m_L.size()), K = nl + m;
    weights(s);
    const double* wre = m_w.data();
    const double* wim = wre + m_n;
    const double* pre = wim + m_n;
    const double* pim = pre + m_n;

    load_column();
    reset(m_A, m_Ap, K, derivative);
    for (int a = 0; a < nl; ++a) {
        const int i = m_L[static_cast<std::size_t>(a)];
        m_A(a, a) = m_diag[a];
        for (int r = 0; r < m; ++r) m_A(a, nl + r) = m_A(nl + r, a) = m_phi(r, i);
    }
    for (int r = 0; r < m; ++r) {
        const double* pr = m_phi.row(r).data();  // row-major: the modes of item r contiguous
        for (int q = r; q < m; ++q) {
            const double* pq = m_phi.row(q).data();
            double gr = 0.0, gi = 0.0;
            if (derivative) {
                double hr = 0.0, hi = 0.0;
                for (int i = 0; i < m_n; ++i) {
                    const double f = pr[i] * pq[i];
                    gr += f * wre[i];
                    gi += f * wim[i];
                    hr += f * pre[i];
                    hi += f * pim[i];
                }
                m_Ap(nl + r, nl + q) = m_Ap(nl + q, nl + r) = cd(hr, hi);
            } else {
                for (int i = 0; i < m_n; ++i) {
                    const double f = pr[i] * pq[i];
                    gr += f * wre[i];
                    gi += f * wim[i];
                }
            }
            m_A(nl + r, nl + q) = m_A(nl + q, nl + r) = cd(gr, gi);
        }
        m_A(nl + r, nl + r) += m_diag[nl + r];
    }
    if (derivative) {
        for (int k = 0; k < K; ++k) m_Ap(k, k) += m_diag_p[k];
    }
}

std::complex<double> Characteristic::derivative_form(
    const Eigen::Ref<const Eigen::VectorXcd>& v) const {
    return form_and_project(v.data());
}

std::complex<double> Characteristic::form_and_project(const cd* v) const {
    // A' = diag(m_diag_p) + Σ_{i∉L} d(1/D_i)/ds φ_i φ_iᵀ on the item block (the coupling
    // Φ_L is constant): vᵀA'v in O(mn), without forming A'
    const int m = m_m, nl = static_cast<int>(m_L.size()), n = m_n;
    cd out = 0.0;
    for (int k = 0; k < nl + m; ++k) out += mul(m_diag_p[k], mul(v[k], v[k]));
    const double* pre = m_w.data() + 2 * static_cast<std::size_t>(n);
    const double* pim = pre + n;
    // y_i = φ_iᵀ v over the items, item by item along the contiguous rows of φ (row-major)
    double* yr = m_y.data();
    double* yi = yr + n;
    std::fill(m_y.begin(), m_y.end(), 0.0);
    for (int r = 0; r < m; ++r) {
        const double* pr = m_phi.row(r).data();
        const double vr = v[nl + r].real(), vi = v[nl + r].imag();
        for (int i = 0; i < n; ++i) {
            yr[i] += pr[i] * vr;
            yi[i] += pr[i] * vi;
        }
    }
    // Σ (1/D_i)' y_i², the kept modes' (1/D_i)' being 0
    double sr = 0.0, si = 0.0;
    for (int i = 0; i < n; ++i) {
        const double zr = yr[i] * yr[i] - yi[i] * yi[i], zi = 2.0 * yr[i] * yi[i];
        sr += pre[i] * zr - pim[i] * zi;
        si += pre[i] * zi + pim[i] * zr;
    }
    return out + cd(sr, si);
}

bool Characteristic::root(cd seed, const std::vector<cd>& deflate, double max_step, cd& s) {
    // Newton on the eigenvalue of A(s) nearest zero first where A is larger than 2 x 2: one
    // factorization per step and O(K²) besides, where the trace of A⁻¹A' costs K solves (O(K³):
    // the cost that grows with the number of items; at K <= 2 the trace is the cheaper, its
    // two solves against the eigenvector's start). With roots to deflate, or should it not
    // settle within max_step of the seed, Newton on det A decides as before.
    keep_near(seed, false, max_step);  // the kept modes L, for all three
    m_null_ready = false;
    m_block = false;
    if (deflate.empty() && static_cast<int>(m_L.size()) + m_m > 2) {
        if (m_m >= kFrozenItems && frozen_root(seed, max_step, s) &&
            std::norm(s - seed) < max_step * max_step) {
            return true;
        }
        m_block = false;  // eigen_root and det_root factor A itself
        m_null_ready = false;
        if (eigen_root(seed, max_step, s) && std::norm(s - seed) < max_step * max_step) {
            return true;
        }
    }
    return det_root(seed, deflate, max_step, s);
}

void Characteristic::start_vector() {
    const int K = static_cast<int>(m_L.size()) + m_m;
    m_v.resize(K);
    for (int k = 0; k < K; ++k) m_v[k] = cd(1.0, 0.1 * (k + 1));  // no structure of its own
}

bool Characteristic::inverse_iteration(int passes, double& scale) {
    for (int pass = 0; pass < passes; ++pass) {
        m_u.resize(m_v.rows());
        m_u.map() = m_v.map();
        shift_solve(m_v.data());
        scale = m_v.map().norm();
        if (!(scale > 0.0) || !std::isfinite(scale)) return false;
        m_v.map() /= scale;
    }
    return true;
}

bool Characteristic::factor_block() {
    const int m = m_m, nl = static_cast<int>(m_L.size()), n = m_n;
    const double* wre = m_w.data();
    const double* wim = wre + n;
    m_wabs.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) m_wabs[i] = std::sqrt(wre[i] * wre[i] + wim[i] * wim[i]);
    // per item: A_rr = (1/κ_r + 1/(m_r s²)) + G_rr, and Σ_i φ_i(x_r)² |1/D_i| / |A_rr|, its
    // coupling through G to the others in the scaled norm
    m_inv_t.resize(static_cast<std::size_t>(m));
    m_ratio.resize(static_cast<std::size_t>(m));
    double total = 0.0;
    for (int r = 0; r < m; ++r) {
        const double* pr = m_phi.row(r).data();
        double gr = 0.0, gi = 0.0, ga = 0.0;
        for (int i = 0; i < n; ++i) {
            const double f = pr[i] * pr[i];
            gr += f * wre[i];
            gi += f * wim[i];
            ga += f * m_wabs[i];
        }
        const cd t = m_diag[nl + r] + cd(gr, gi);
        const double t2 = std::norm(t);
        if (!(t2 > 0.0) || !std::isfinite(t2)) return false;  // an item at resonance to round-off
        m_inv_t[static_cast<std::size_t>(r)] = std::conj(t) / t2;
        const double ratio = ga / std::sqrt(t2);
        m_ratio[static_cast<std::size_t>(r)] = ratio;
        total += ratio;
    }
    // the block: the most strongly coupled items first, until those left out are weakly coupled
    m_rank.resize(static_cast<std::size_t>(m));
    std::iota(m_rank.begin(), m_rank.end(), 0);
    std::sort(m_rank.begin(), m_rank.end(), [&](int a, int b) {
        const double ra = m_ratio[static_cast<std::size_t>(a)];
        const double rb = m_ratio[static_cast<std::size_t>(b)];
        return ra > rb || (ra == rb && a < b);  // ties by index: the same block on any platform
    });
    m_block_items.clear();
    m_in_block.assign(static_cast<std::size_t>(m), 0);
    for (int q = 0; q < m && total > kBlockCoupling; ++q) {
        const int r = m_rank[static_cast<std::size_t>(q)];
        if (2 * (static_cast<int>(m_block_items.size()) + 1) > m) return false;
        m_block_items.push_back(r);
        m_in_block[static_cast<std::size_t>(r)] = 1;
        total -= m_ratio[static_cast<std::size_t>(r)];
    }
    std::sort(m_block_items.begin(), m_block_items.end());
    const int nb = static_cast<int>(m_block_items.size()), Kb = nl + nb;
    m_P.resize(Kb, Kb);
    m_P.setZero();
    // the kept modes' rows, with the items outside the block eliminated into them:
    // −D_a δ_ab − Σ_k φ_{k,i_a} φ_{k,i_b} / A_kk
    for (int a = 0; a < nl; ++a) m_P(a, a) = m_diag[a];
    for (int r = 0; r < m; ++r) {
        if (m_in_block[static_cast<std::size_t>(r)]) continue;
        const cd it = m_inv_t[static_cast<std::size_t>(r)];
        for (int a = 0; a < nl; ++a) {
            const cd fa = m_phi(r, m_L[static_cast<std::size_t>(a)]) * it;
            for (int b = 0; b < nl; ++b) {
                m_P(a, b) -= fa * m_phi(r, m_L[static_cast<std::size_t>(b)]);
            }
        }
    }
    // the block's items: their coupling to the kept modes, and G among them
    for (int j = 0; j < nb; ++j) {
        const int r = m_block_items[static_cast<std::size_t>(j)];
        const double* pr = m_phi.row(r).data();
        for (int a = 0; a < nl; ++a) {
            m_P(a, nl + j) = m_P(nl + j, a) = pr[m_L[static_cast<std::size_t>(a)]];
        }
        m_P(nl + j, nl + j) = inv(m_inv_t[static_cast<std::size_t>(r)]);
        for (int l = j + 1; l < nb; ++l) {
            const double* pq = m_phi.row(m_block_items[static_cast<std::size_t>(l)]).data();
            double gr = 0.0, gi = 0.0;
            for (int i = 0; i < n; ++i) {
                const double f = pr[i] * pq[i];
                gr += f * wre[i];
                gi += f * wim[i];
            }
            m_P(nl + j, nl + l) = m_P(nl + l, nl + j) = cd(gr, gi);
        }
    }
    return m_lu.factor(m_P);
}

void Characteristic::solve_block(cd* x) const {
    const int m = m_m, nl = static_cast<int>(m_L.size());
    const int nb = static_cast<int>(m_block_items.size());
    // the items outside the block: q_k = x_k / A_kk, and their part of the kept modes' rows
    for (int r = 0; r < m; ++r) {
        if (m_in_block[static_cast<std::size_t>(r)]) continue;
        const cd q = mul(x[nl + r], m_inv_t[static_cast<std::size_t>(r)]);
        x[nl + r] = q;
        for (int a = 0; a < nl; ++a) x[a] -= m_phi(r, m_L[static_cast<std::size_t>(a)]) * q;
    }
    // the block
    m_xb.resize(nl + nb);
    cd* y = m_xb.data();
    for (int a = 0; a < nl; ++a) y[a] = x[a];
    for (int j = 0; j < nb; ++j) y[nl + j] = x[nl + m_block_items[static_cast<std::size_t>(j)]];
    m_lu.solve(y);
    for (int a = 0; a < nl; ++a) x[a] = y[a];
    for (int j = 0; j < nb; ++j) x[nl + m_block_items[static_cast<std::size_t>(j)]] = y[nl + j];
    // back to the items outside: x_k = q_k − Σ_a φ_{k,i_a} x_a / A_kk
    if (nl == 0) return;
    for (int r = 0; r < m; ++r) {
        if (m_in_block[static_cast<std::size_t>(r)]) continue;
        cd acc = 0.0;
        for (int a = 0; a < nl; ++a) acc += m_phi(r, m_L[static_cast<std::size_t>(a)]) * y[a];
        x[nl + r] -= mul(acc, m_inv_t[static_cast<std::size_t>(r)]);
    }
}

bool Characteristic::eigen_root(cd seed, double max_step, cd& s) {
    s = seed;
    double prev2 = 0.0;  // |delta|² of the previous step (0: none, or clipped)
    start_vector();
    for (int it = 0; it < 50; ++it) {
        eval(s, false);
        if (!m_lu.factor(m_A)) {  // A singular at s: s is a root
            m_root = s;
            return true;
        }
        // inverse iteration towards the null vector v (twice at the seed, from the generic
        // start); then with u the vector before the last solve, A v = u / |A⁻¹u|
        double scale = 1.0;
        if (!inverse_iteration(it == 0 ? 2 : 1, scale)) return false;
        // the eigenvalue's Newton step, A complex symmetric (vᵀ is the left vector):
        // delta = −vᵀA v / vᵀA'v
        const cd num = (m_v.map().transpose() * m_u.map()).value() / scale;
        const cd den = derivative_form(m_v.map());
        if (!(std::norm(den) > 0.0) || !std::isfinite(std::norm(num))) return false;
        if (newton_step(s, cd(-num * inv(den)), max_step, prev2)) {
            m_root = s;
            return true;
        }
    }
    return false;
}

bool Characteristic::frozen_root(cd seed, double max_step, cd& s) {
    const int K = static_cast<int>(m_L.size()) + m_m;
    s = seed;
    // the shift: the block where the items outside it couple weakly (no A formed), else A
    m_block = m_block_allowed && m_m >= kBlockItems;
    if (m_block) {
        weights(s);
        m_block = factor_block();
    }
    if (!m_block) {
        eval(s, false);
        if (!m_lu.factor(m_A)) return false;  // A singular at the seed: eigen_root decides
    }
    int factorizations = 1;
    bool block_again = false;  // the block factored again at a later s
    bool fresh = true;  // A factored at s: v is updated by inverse iteration
    start_vector();
    m_u.resize(K);
    m_r.resize(K);
    double prev_change = HUGE_VAL;
    for (int it = 0; it < kFrozenSteps; ++it) {
        const bool inverse = fresh;
        if (fresh) {
            // inverse iteration at the shift (twice from the generic start); weights() is at s
            double scale = 1.0;
            if (!inverse_iteration(it == 0 ? 2 : 1, scale)) return false;
            fresh = false;
        } else {
            weights(s);
        }
        // r = A(s)v: Newton's step on vᵀA(s)v = 0, and the residual of v
        const cd den = apply(m_v.data(), m_r.data());
        const cd num = (m_v.map().transpose() * m_r.map()).value();
        if (!(std::norm(den) > 0.0) || !std::isfinite(std::norm(num))) return false;
        const cd delta = -num * inv(den);
        const double len = std::sqrt(std::norm(delta));
        if (!(len <= max_step)) return false;  // far from the root: eigen_root's clipped steps
        // the residual step v − A(σ)⁻¹A(s)v (σ the shift of the LU; where A was just factored
        // at s, inverse iteration has taken its place), and the change of v's direction (the
        // part of the correction off v: v's scale and phase are free)
        double change = HUGE_VAL;
        if (!inverse) {
            shift_solve(m_r.data());
            if (m_block) {
                // Olsen's correction: P⁻¹r less its part along P⁻¹v, so that the correction
                // has no component along v (vᵀ correction = 0). The block tilts its own
                // near-null direction off v by the coupling it leaves out, and the residual
                // step alone would amplify that tilt by 1/|P's smallest eigenvalue|.
                m_u.map() = m_v.map();
                shift_solve(m_u.data());
                const cd vt = (m_v.map().transpose() * m_u.map()).value();
                if (!(std::norm(vt) > 0.0) || !std::isfinite(std::norm(vt))) return false;
                const cd eps = (m_v.map().transpose() * m_r.map()).value() * inv(vt);
                m_r.map() -= eps * m_u.map();
            }
            const cd along = (m_v.map().adjoint() * m_r.map()).value();
            m_u.map() = m_r.map() - along * m_v.map();
            m_v.map() -= m_r.map();
            const double nv = m_v.map().norm();
            if (!(nv > 0.0) || !std::isfinite(nv)) return false;
            m_v.map() /= nv;
            change = m_u.map().norm() / nv;
        }
        s += delta;
        // linear convergence at the rate change/prev_change: what is left of v's error after
        // this step is about rate x change (no rate before two residual steps)
        const double left =
            prev_change < HUGE_VAL ? change * std::min(1.0, change / prev_change) : change;
        if (len <= kRootAccuracy * std::abs(s) && left <= kFrozenNull) {
            m_root = s;
            m_null_ready = true;
            if (m_block) ++m_block_roots;
            return true;
        }
        if (change > kFrozenRate * prev_change) {
            // slow: the shift is too far from the root (or, for the block, the items outside
            // it couple too strongly); factor again, at s: the block once more (v kept: inverse
            // iteration on the block would tilt it again), then A
            if (++factorizations > kFrozenFactorizations) return false;
            bool again = false;
            if (m_block && !block_again) {
                weights(s);
                again = factor_block();
            }
            if (again) {
                block_again = true;
            } else {
                m_block = false;
                eval(s, false);
                if (!m_lu.factor(m_A)) return false;
                fresh = true;
            }
            change = HUGE_VAL;
        }
        prev_change = change;
    }
    return false;
}

bool Characteristic::det_root(cd seed, const std::vector<cd>& deflate, double max_step, cd& s) {
    s = seed;
    double prev2 = 0.0;  // |delta|² of the previous step (0: none, or clipped)
    const int K = static_cast<int>(m_L.size()) + m_m;
    for (int it = 0; it < 50; ++it) {
        // on a root divided out (to kSameRoot, as the caller judges a root taken): that root
        // again, a multiple one (identical items at one point, whose relative modes share the
        // item's pole). The quotient's Newton would only creep back to it, and A is singular
        // there to round-off, so that each search of the caller's would end on it: no new root
        if (on_a_root(s, deflate)) return false;
        eval(s);
        // (det A)'/det A = tr(A⁻¹ A'): in closed form up to 2 x 2, else column by column
        cd g = 0.0;
        bool regular = true;
        if (K <= 2) {
            regular = small_log_det_derivative(K, m_A.data(), m_Ap.data(), g);
        } else if ((regular = m_lu.factor(m_A))) {
            m_v.resize(K);
            g = m_lu.trace_of_solve(m_Ap, m_v.data());
        }
        if (!regular) {  // A singular at s: s is a root
            m_root = s;
            return true;
        }
        for (const cd& d : deflate) g -= inv(s - d);
        if (!std::isfinite(g.real()) || !std::isfinite(g.imag())) {
            m_root = s;
            return true;
        }
        if (newton_step(s, cd(-inv(g)), max_step, prev2)) {
            m_root = s;
            return true;
        }
    }
    return false;
}

void Characteristic::eval_undamped(double w, bool derivative) {
    // s = iω with every damping zero: D_i = Ω_i² − ω², 1/κ_r = 1/k_r, 1/(m_r s²) = −1/(m_r ω²),
    // all real; d/dω of 1/D_i is 2ω/D_i²
    const int m = m_m, nl = static_cast<int>(m_L.size()), K = nl + m;
    const double w2 = w * w;
    double* g = m_w.data();
    double* gp = g + m_n;
    inverse_d_undamped(m_n, m_Om2.data(), w, g, gp);
    for (int i : m_L) g[i] = gp[i] = 0.0;  // the kept modes, as in eval()
    m_diag_pr.resize(K);
    reset(m_Ar, m_Apr, K, derivative);
    for (int a = 0; a < nl; ++a) {
        const int i = m_L[static_cast<std::size_t>(a)];
        m_Ar(a, a) = w2 - m_Om2[i];
        m_diag_pr[a] = 2.0 * w;
        for (int r = 0; r < m; ++r) m_Ar(a, nl + r) = m_Ar(nl + r, a) = m_phi(r, i);
    }
    for (int r = 0; r < m; ++r) {
        const double* pr = m_phi.row(r).data();
        for (int q = r; q < m; ++q) {
            const double* pq = m_phi.row(q).data();
            double G = 0.0, Gp = 0.0;
            for (int i = 0; i < m_n; ++i) {
                const double f = pr[i] * pq[i];
                G += f * g[i];
                Gp += f * gp[i];
            }
            m_Ar(nl + r, nl + q) = m_Ar(nl + q, nl + r) = G;
            if (derivative) m_Apr(nl + r, nl + q) = m_Apr(nl + q, nl + r) = Gp;
        }
        const double iw2 = 1.0 / (m_mass[r] * w2);
        m_Ar(nl + r, nl + r) += 1.0 / m_k[r] - iw2;
        m_diag_pr[nl + r] = 2.0 * iw2 / w;
    }
    if (derivative) {
        for (int k = 0; k < K; ++k) m_Apr(k, k) += m_diag_pr[k];
    }
}

bool Characteristic::undamped_root(double w_seed, double max_step, double& w) {
    if (m_block_allowed && m_m >= kUndampedBlockItems) {
        // frozen_root on A(s) with every damping zero: A(iω) is then real and its root s = iω
        // (complex arithmetic, but no LU of A where the block serves: O(mn) a step, against
        // O(m²n + K³) for each step below)
        // the zero arrays of assign() in place of the damping, which they hold meanwhile
        m_c1.swap(m_no_damping_n);
        m_c.swap(m_no_damping_m);
        keep_near(cd(0.0, w_seed), true, max_step);
        cd s = 0.0;
        const bool ok = frozen_root(cd(0.0, w_seed), max_step, s);
        m_c1.swap(m_no_damping_n);
        m_c.swap(m_no_damping_m);
        m_block = false;
        m_null_ready = false;  // residues() is for the damped roots of root()
        if (ok && std::norm(s - cd(0.0, w_seed)) < max_step * max_step) {
            w = s.imag();
            return true;
        }
    }
    keep_near(cd(0.0, w_seed), true, max_step);
    const int m = m_m, nl = static_cast<int>(m_L.size()), K = nl + m;
    auto finish = [&](double root) {
        w = root;
        return true;
    };
    // Newton on the eigenvalue of A nearest zero (K > 2), as eigen_root: v by inverse
    // iteration, the step −vᵀA v / vᵀA'v, vᵀA'v in O(mn)
    if (K > 2) {
        bool ok = false;
        double x = w_seed, prev2 = 0.0;
        m_vr.resize(K);
        for (int k = 0; k < K; ++k) m_vr[k] = 1.0 + 0.1 * (k + 1);  // no structure of its own
        for (int it = 0; it < 50 && !ok; ++it) {
            eval_undamped(x, false);
            if (!m_lur.factor(m_Ar)) return finish(x);  // A singular at x: x is a root
            double scale = 1.0;
            bool bad = false;
            for (int pass = 0; pass < (it == 0 ? 2 : 1); ++pass) {
                m_ur.resize(K);
                m_ur.map() = m_vr.map();
                m_lur.solve(m_vr.data());
                scale = m_vr.map().norm();
                if (!(scale > 0.0) || !std::isfinite(scale)) bad = true;
                if (bad) break;
                m_vr.map() /= scale;
            }
            if (bad) break;
            const double num = m_vr.map().dot(m_ur.map()) / scale;
            double den = 0.0;
            for (int k = 0; k < K; ++k) den += m_diag_pr[k] * m_vr[k] * m_vr[k];
            const double* gp = m_w.data() + m_n;
            for (int i = 0; i < m_n; ++i) {
                if (gp[i] == 0.0) continue;
                double y = 0.0;
                for (int r = 0; r < m; ++r) y += m_phi(r, i) * m_vr[nl + r];
                den += gp[i] * y * y;
            }
            if (!(std::abs(den) > 0.0) || !std::isfinite(num)) break;
            ok = newton_step(x, -num / den, max_step, prev2);
            if (!ok && std::abs(x - w_seed) >= kLostSteps * max_step) break;  // lost: det A
        }
        if (ok && std::abs(x - w_seed) < max_step) return finish(x);
    }
    // Newton on det A: (det A)'/det A = tr(A⁻¹ A'), as det_root
    double x = w_seed, prev2 = 0.0;
    for (int it = 0; it < 50; ++it) {
        eval_undamped(x, true);
        double gsum = 0.0;  // (det A)'/det A, in closed form up to 2 x 2
        if (K <= 2) {
            if (!small_log_det_derivative(K, m_Ar.data(), m_Apr.data(), gsum)) return finish(x);
        } else {
            if (!m_lur.factor(m_Ar)) return finish(x);
            m_vr.resize(K);
            gsum = m_lur.trace_of_solve(m_Apr, m_vr.data());
        }
        if (!std::isfinite(gsum)) return finish(x);
        if (newton_step(x, -1.0 / gsum, max_step, prev2)) return finish(x);
        if (std::abs(x - w_seed) >= kLostSteps * max_step) return false;  // lost
    }
    return false;
}

int Characteristic::undamped_count(double w) {
    // With f the items' spring forces, u their displacements and q the beam's modal
    // coordinates, K − ω²M is congruent (a Schur complement) to the symmetric matrix of (q, u, f)
    // whose f-block is −diag(1/k); eliminating u (−ω² diag(m), negative) and q
    // (diag(Ω_i² − ω²)) instead leaves −T(iω). Sylvester: ν(ω) + m = m + #{Ω_i < ω} + pos(T).
    const int m = m_m;
    double* g = m_w.data();
    inverse_d_undamped(m_n, m_Om2.data(), w, g, nullptr);
    for (int i = 0; i < m_n; ++i) {
        if (!std::isfinite(g[i])) return undamped_count(std::nextafter(w, HUGE_VAL));  // ω = Ω_i
    }
    const int below = modes_below(w);
    m_T.resize(m, m);
    const double w2 = w * w;
    for (int r = 0; r < m; ++r) {
        const double* pr = m_phi.row(r).data();
        for (int q = r; q < m; ++q) {
            const double* pq = m_phi.row(q).data();
            double G = 0.0;
            for (int i = 0; i < m_n; ++i) G += pr[i] * pq[i] * g[i];
            m_T(r, q) = m_T(q, r) = G;
        }
        m_T(r, r) += 1.0 / m_k[r] - 1.0 / (m_mass[r] * w2);
    }
    m_inertia.compute(m_T, Eigen::EigenvaluesOnly);
    m_null_ready = false;
    if (m_inertia.info() != Eigen::Success) return -1;
    return below + static_cast<int>((m_inertia.eigenvalues().array() > 0.0).count());
}

void Characteristic::polish_item_entries(cd s) {
    // The null vector's solve fixes the items' entries only to the backward error of the whole
    // of A, whose kept modes' rows (D ~ |s|²) dwarf an item's (1/κ_r + 1/(m_r s²) + G_rr).
    // An item the mode barely moves (one next to a clamped end, at a beam mode's pole) has a
    // force f_r far below that: its residues kept no digit. Its own row of
    // A v = 0 gives it from terms of its own size: f_r = −(Σ_{k≠r} A_rk v_k) / A_rr. Solved,
    // by the rule of ModePolish: every item but the mode's largest entry in the mass metric
    // (U_a as it is, u_r = −f_r/(m_r s²) weighted by √m_r) whose row is off resonance,
    // rel ≥ kPolishSeparation · min(1, share), all at once, A_SS f_S = −Σ_{k∉S} A_Sk v_k
    // (sweeps from row to row need not converge: two such items near each other in
    // frequency), from A as residues() formed it at the root. After frozen_root (kFrozenItems
    // items or more) A is not formed, and forming its rows would cost O(m² n) a pole: that
    // null vector is kept as it is (docs/derivation.md Part IV §2, "Residue").
    const int m = m_m, nl = static_cast<int>(m_L.size());
    const double abs_s2 = std::norm(s);
    const double abs_s4 = abs_s2 * abs_s2;
    m_polish_index.clear();
    double top2 = 0.0;  // the largest entry in the mass metric, squared
    int carrier = -1;   // an item, or -1: a kept beam mode
    for (int a = 0; a < nl; ++a) top2 = std::max(top2, std::norm(m_v[a]));
    for (int r = 0; r < m; ++r) {
        const double w2 = std::norm(m_v[nl + r]) / (m_mass[r] * abs_s4);
        if (w2 > top2) top2 = w2, carrier = r;
    }
    if (!(top2 > 0.0) || !std::isfinite(top2)) return;
    const double sep2 = kPolishSeparation * kPolishSeparation;
    for (int r = 0; r < m; ++r) {
        if (r == carrier) continue;
        const double share2 = std::norm(m_v[nl + r]) / (m_mass[r] * abs_s4) / top2;
        const cd Arr = m_A(nl + r, nl + r);
        const cd G = Arr - m_diag[nl + r];  // G_rr = Σ_{i∉L} φ_i(x_r)² / D_i
        // rel = |A_rr| / (|1/κ_r| + 1/(m_r |s|²) + |G_rr|), compared squared
        const double scale = 1.0 / std::sqrt(std::norm(m_k[r] + m_c[r] * s)) +
                             1.0 / (m_mass[r] * abs_s2) + std::sqrt(std::norm(G));
        const double rel2 = std::norm(Arr) / (scale * scale);
        if (rel2 > 0.0 && rel2 >= sep2 * std::min(1.0, share2)) m_polish_index.push_back(r);
    }
    const int p = static_cast<int>(m_polish_index.size());
    if (p == 0) return;
    m_polish_rhs.resize(p);
    // −Σ_{k∉S} A_rk v_k and A_SS
    auto& A = m_polish_lu_matrix;
    A.resize(p, p);
    for (int a = 0; a < p; ++a) {
        const int r = m_polish_index[static_cast<std::size_t>(a)];
        cd acc = 0.0;
        for (int k = 0; k < nl; ++k) acc += mul(m_A(nl + r, k), m_v[k]);
        std::size_t next = 0;
        for (int q = 0; q < m; ++q) {
            if (next < m_polish_index.size() && m_polish_index[next] == q) {
                ++next;
                continue;
            }
            acc += mul(m_A(nl + r, nl + q), m_v[nl + q]);
        }
        m_polish_rhs[a] = -acc;
        for (int b = 0; b < p; ++b) {
            A(a, b) = m_A(nl + r, nl + m_polish_index[static_cast<std::size_t>(b)]);
        }
    }
    if (!m_polish_lu.factor(A)) return;  // singular: another pole at s; the entries stay
    m_polish_lu.solve(m_polish_rhs.data());
    for (int a = 0; a < p; ++a) {
        if (!std::isfinite(m_polish_rhs[a].real()) || !std::isfinite(m_polish_rhs[a].imag())) {
            return;
        }
    }
    for (int a = 0; a < p; ++a) {
        m_v[nl + m_polish_index[static_cast<std::size_t>(a)]] = m_polish_rhs[a];
    }
}

void Characteristic::residues(Eigen::VectorXcd& R) {
    const int m = m_m, nl = static_cast<int>(m_L.size());
    cd s = m_root;
    if (m_null_ready) {
        // frozen_root's null vector: b at the root in O(mn), no factorization
        weights(s);
        load_column();
    } else {
        // A is singular at the root to round-off: inverse iteration there gives its null
        // vector (should a pivot come out exactly zero, a point 1e-12 |s| off the root serves
        // as well)
        m_block = false;
        eval(s, false);
        const int K = static_cast<int>(m_A.rows());
        // up to 2 x 2 the null vector in closed form: (a₁₀, −a₀₀) or (a₁₁, −a₁₀), the one
        // from the larger row (each is orthogonal to its row, and to the other row to det A)
        const cd* a = m_A.data();
        const double n0 = K == 2 ? std::norm(a[0]) + std::norm(a[1]) : 0.0;
        const double n1 = K == 2 ? std::norm(a[1]) + std::norm(a[3]) : 0.0;
        if (K == 1) {
            m_v.resize(1);
            m_v[0] = 1.0;
        } else if (K == 2 && std::max(n0, n1) > 0.0) {
            m_v.resize(2);
            m_v[0] = n0 >= n1 ? a[1] : a[3];
            m_v[1] = n0 >= n1 ? -a[0] : -a[1];
        } else {
            if (!m_lu.factor(m_A)) {
                s *= 1.0 + 1e-12;
                eval(s, false);
                m_lu.factor(m_A);
            }
            start_vector();
            double scale = 1.0;
            inverse_iteration(2, scale);  // a zero or non-finite norm leaves R not finite
        }
    }
    if (!m_null_ready) polish_item_entries(s);  // frozen_root's null vector: no A formed
    // Eq. IV.3
    const cd den = derivative_form(m_v.map());
    const cd vb = (m_v.map().transpose() * m_b.map()).value();
    R.resize(m);
    const cd f = vb * inv(s * s * den);
    for (int r = 0; r < m; ++r) R[r] = -m_v[nl + r] * f / m_mass[r];
}

}  // namespace beamequip::detail
