#pragma once
// Internal (not installed): the reduced characteristic matrix of Eq. 1.6, Newton's method on
// its determinant, and exact residues at its roots. docs/derivation.md (Part IV) §2.
//
// With f_r = κ_r(s)(u_r − y(x_r)) the spring force of item r (κ = k + c s), u_r = −f_r/(m_r s²)
// and the beam modes L near the pole kept as unknowns, Eq. 1.6 in the Laplace domain reads
//
//   [ −diag(D_l)   Φ_Lᵀ ] [U_L]     [ φ_L(x_p)   ]
//   [  Φ_L         T(s) ] [ f ] = − [ G_p(s)     ] p,      D_i = s² + 2ζ_iΩ_i s + Ω_i²,
//
// T = diag(1/κ_r + 1/(m_r s²)) + G(s), G_{rq} = Σ_{i∉L} φ_i(x_r)φ_i(x_q)/D_i,
// G_p,r = Σ_{i∉L} φ_i(x_r)φ_i(x_p)/D_i. The matrix A(s) is complex symmetric; its determinant
// vanishes exactly at the poles of the system (keeping the beam modes near s explicit clears
// their poles from G). Only Ω_i, ζ_i and φ_i at the item and load points enter.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <cstddef>
#include <new>
#include <vector>

#include "beamequip/system.hpp"

namespace beamequip::detail {

/// a b without the C99 Annex G checks of std::complex multiplication (the same value for
/// finite operands; a NaN, should one arise, propagates all the same): the innermost operation
/// of the small LU and of the envelope's recurrences.
inline std::complex<double> mul(std::complex<double> a, std::complex<double> b) {
    return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}
/// Re(a b), the same way.
inline double mul_re(std::complex<double> a, std::complex<double> b) {
    return a.real() * b.real() - a.imag() * b.imag();
}

/// a b for real operands, beside mul() for complex ones (SmallLUOf is written once for both).
inline double mul(double a, double b) { return a * b; }

/// 1/z without the C99 Annex G special cases of complex division (z finite and nonzero where
/// it is used); the real overload beside it for code written once for both.
inline std::complex<double> inv(std::complex<double> z) { return std::conj(z) / std::norm(z); }
inline double inv(double x) { return 1.0 / x; }

/// e^z as e^{Re z} (cos Im z, sin Im z), for finite z of moderate size (Re z ≤ 0 in the
/// envelope's recurrences): the value of std::exp there, without the special cases of C99
/// Annex G that make its call several times dearer than its two real functions.
inline std::complex<double> exp_finite(std::complex<double> z) {
    const double r = std::exp(z.real());
    return {r * std::cos(z.imag()), r * std::sin(z.imag())};
}

/// A dynamic matrix or column vector (Plain: its Eigen type) whose storage keeps its capacity
/// when it is resized: the entries live in a std::vector, seen through an Eigen::Map that
/// resize() re-seats. An Eigen matrix frees and allocates again at every change of size, and
/// the characteristic's size K = |L| + m changes from pole to pole. Not copyable (the map
/// would point into the other's storage).
template <class Plain>
class Reusable {
public:
    using Scalar = typename Plain::Scalar;
    using Map = Eigen::Map<Plain>;

    Reusable() = default;
    Reusable(const Reusable&) = delete;
    Reusable& operator=(const Reusable&) = delete;

    /// rows x cols, entries unspecified; no allocation within the largest size so far.
    void resize(Eigen::Index rows, Eigen::Index cols) {
        const auto need = static_cast<std::size_t>(rows * cols);
        if (m_storage.size() < need) m_storage.resize(need);
        new (&m_map) Map(m_storage.data(), rows, cols);  // re-seating a Map, as Eigen documents
    }
    /// A column vector of `size` entries.
    void resize(Eigen::Index size) { resize(size, 1); }
    void setZero() { m_map.setZero(); }

    Map& map() { return m_map; }
    const Map& map() const { return m_map; }
    Scalar& operator()(Eigen::Index r, Eigen::Index c) { return m_map(r, c); }
    Scalar operator()(Eigen::Index r, Eigen::Index c) const { return m_map(r, c); }
    Scalar& operator[](Eigen::Index i) { return m_map[i]; }
    Scalar operator[](Eigen::Index i) const { return m_map[i]; }
    Scalar* data() { return m_map.data(); }
    const Scalar* data() const { return m_map.data(); }
    Eigen::Index rows() const { return m_map.rows(); }

private:
    std::vector<Scalar> m_storage;
    Map m_map{nullptr, 0, Plain::ColsAtCompileTime == 1 ? 1 : 0};
};

/// LU with partial pivoting of a small real or complex matrix, allocation-free once sized.
template <class Scalar>
struct SmallLUOf {
    using Matrix = Reusable<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>;
    Matrix lu;
    std::vector<int> piv;
    int K = 0;
    /// Factor A; false if a pivot is exactly zero (A singular) or not finite.
    bool factor(const Matrix& A);
    /// Solve A x = b in place (x holds b on entry).
    void solve(Scalar* x) const;
    /// tr(A⁻¹ B) of the factored A, column by column (`work`: K entries of scratch).
    Scalar trace_of_solve(const Matrix& B, Scalar* work) const {
        Scalar t = 0.0;
        for (int c = 0; c < K; ++c) {
            for (int r = 0; r < K; ++r) work[r] = B(r, c);
            solve(work);
            t += work[c];
        }
        return t;
    }
};
using SmallLU = SmallLUOf<std::complex<double>>;

class Characteristic {
public:
    using cd = std::complex<double>;

    /// The data of Eq. 1.6 for a load at x_p.
    Characteristic(const System& system, const Point& x_p);
    /// The same, with the load's mode shapes phi_i(x_p) (n) already at hand (x_p checked).
    Characteristic(const System& system, const Eigen::VectorXd& phi_p);
    /// Prepare for another system and load, as the constructor does, in this object's storage:
    /// a characteristic kept between calls allocates nothing more for systems of one size.
    void assign(const System& system, const Eigen::VectorXd& phi_p);

    /// The beam modes whose poles lie within a quarter of |s| of s (kKeptRadius) and, for a
    /// root search with steps of at most max_step (> 0), within 8 max_step (kKeptSteps): kept
    /// explicit by root() and undamped_root().
    const std::vector<int>& near(cd s, double max_step = 0.0);

    /// A(s), the right-hand side b(s) per unit p and, with `derivative`, A'(s), for the modes
    /// L = near(seed).
    void eval(cd s, bool derivative = true);

    /// vᵀ A'(s) v at the s of the last eval() (with or without `derivative`), in O(mn).
    cd derivative_form(const Eigen::Ref<const Eigen::VectorXcd>& v) const;

    /// A root of det A(s) near `seed` by Newton's method, each step at most `max_step` long:
    /// on the eigenvalue of A nearest zero (with A factored once where that converges fast,
    /// frozen_root; else O(K²) a step besides the factorization), or on
    /// det A itself with the roots `deflate` divided out (given any, or where the first does
    /// not settle within max_step of the seed). Returns false if it does not converge, or once
    /// its iterate is within kSameRoot of a root divided out (a multiple root: no new one
    /// there); on success `s` is the root and residues() gives the residues there.
    bool root(cd seed, const std::vector<cd>& deflate, double max_step, cd& s);

    /// A root s = iω near i w_seed of det A with every damping (items and structure) left
    /// out: an undamped natural frequency ω. By Newton's method on the real ω, on which A(iω)
    /// is then real symmetric (a quarter of the complex arithmetic), with the beam modes near
    /// i w_seed kept, the same two paths (the eigenvalue nearest zero where A is larger than
    /// 2 x 2, else det A) and the same stopping rule as root(), each step at most `max_step`
    /// long. Returns false if it does not converge, or once its iterate is 3 max_step from the
    /// seed (a root there is not the seed's); on success `w` is the frequency [rad/s].
    /// residues() is undefined after it until the next root(). From kUndampedBlockItems items on
    /// it is frozen_root with every damping zero (the block shift, A(iω) real, the root iω) first.
    bool undamped_root(double w_seed, double max_step, double& w);

    /// ν(ω): how many undamped natural frequencies (every damping left out) lie below ω > 0,
    /// by Sylvester's law of inertia: #{i: Ω_i < ω} plus the positive eigenvalues of the items'
    /// block T(iω) with every beam mode in G (m x m, no mode kept). Exact but where ω is within
    /// round-off of a natural frequency (docs/derivation.md Part IV §3, "The root count").
    /// O(m²n + m³); −1 if the eigen-solver fails. residues() is undefined after it until the
    /// next root().
    int undamped_count(double w);
    /// #{i: Ω_i < ω}, the first term of undamped_count(), in O(n).
    int modes_below(double w) const { return static_cast<int>((m_Om < w).count()); }
    /// After undamped_count(w): the k-th smallest eigenvalue of T(iω), 0 <= k < m. Between two
    /// neighbouring Ω_i it is continuous in ω, and at a root the one at k = m − pos(T) just
    /// above it changes sign.
    double count_eigenvalue(int k) const { return m_inertia.eigenvalues()[k]; }

    /// The residues of the m item displacements at the root found by the last root() call
    /// (one more evaluation and factorization there, but after frozen_root, whose null vector it
    /// takes):
    /// R_r = −v_f[r] (vᵀ b)/(m_r s² vᵀ A' v), v the null vector of A(s) (into R, size m).
    void residues(Eigen::VectorXcd& R);

    int n_items() const { return m_m; }
    /// Whether frozen_root and undamped_root may take the block shift of factor_block()
    /// (default true; false leaves them the LU of A, the reference the block path is tested
    /// against).
    void allow_block_shift(bool allowed) { m_block_allowed = allowed; }
    /// How many roots since the set-up were found with the block shift of factor_block().
    int block_roots() const { return m_block_roots; }

private:
    /// Newton on the eigenvalue of A(s) nearest zero, its null vector by inverse iteration
    /// (the kept modes L = near(seed) set by the caller, root()).
    bool eigen_root(cd seed, double max_step, cd& s);
    /// Newton on det A(s), (det A)'/det A = tr(A⁻¹A'), with the roots `deflate` divided out
    /// (L set by root()).
    bool det_root(cd seed, const std::vector<cd>& deflate, double max_step, cd& s);
    /// eigen_root with A factored once, at the seed (residual inverse iteration): after the
    /// first step, each takes vᵀA(s)v and vᵀA'(s)v in O(mn) and updates the null vector v by
    /// v − A(seed)⁻¹A(s)v, an O(mn + K²) step for eigen_root's O(m²n + K³). Its convergence is
    /// linear, at the rate |s − seed| / (the distance to the next root); false where it is not
    /// fast (the caller then runs eigen_root), or a step would leave max_step. On success m_v is
    /// the null vector at the root, which residues() then takes without another factorization.
    /// From kBlockItems items on, the shift is the block of factor_block() where it can be (no
    /// A formed: O(mn) a step in all), each step with Olsen's correction.
    bool frozen_root(cd seed, double max_step, cd& s);
    /// 1/D_i and d(1/D_i)/ds (into m_w, 0 for the kept modes), the diagonal of A (m_diag) and
    /// that of A' (m_diag_p) at s: all A(s)v and vᵀA'(s)v need, in O(n + K).
    void weights(cd s);
    /// out = A(s) v (K entries each) at the s of the last weights(), without forming A, and
    /// vᵀA'(s)v (derivative_form) from the same sums: O(mn).
    cd apply(const cd* v, cd* out) const;
    /// The entries of m_v (the null vector at the root s, A(s) in m_A) of the items off their
    /// own resonance, solved again from their own rows of A v = 0, so that a force far below
    /// the vector's largest entry keeps its digits (residues(), where it formed A).
    void polish_item_entries(cd s);
    /// derivative_form of v (K entries), leaving y_i = φ_iᵀ v (over the items) in m_y.
    cd form_and_project(const cd* v) const;
    /// b(s), the right-hand side per unit p, into m_b at the s of the last weights(): O(mn).
    void load_column();
    /// m_v sized to A and set to the generic start of inverse iteration.
    void start_vector();
    /// frozen_root's shift without A: at the s of the last weights(), the kept modes L and the
    /// items whose coupling through G to the other items is not small (the block) as a dense
    /// matrix, every other item by its diagonal entry of A alone, eliminated into the kept
    /// modes' rows (an arrowhead). The items are taken into the block by the largest
    /// Σ_i φ_i(x_r)² |1/D_i| / |A_rr| first, until the sum over those left out, which bounds
    /// the coupling among them (the trace of a positive semi-definite matrix bounds its norm;
    /// the coupling left out, G less its diagonal, is at most twice it), is at most
    /// kBlockCoupling. False where the block would hold more than half the items
    /// (the LU of A is then the cheaper shift). O(mn + K_b³), K_b = |L| + block items.
    bool factor_block();
    /// x ← P⁻¹x for the shift of factor_block() (K entries), O(|L| m + K_b²).
    void solve_block(cd* x) const;
    /// x ← (the shift)⁻¹ x: the LU of A, or the block of factor_block() where m_block is set.
    void shift_solve(cd* x) const {
        if (m_block) {
            solve_block(x);
        } else {
            m_lu.solve(x);
        }
    }
    /// `passes` steps of inverse iteration on the shift (shift_solve: the LU of A, or the
    /// block): m_v ← A⁻¹m_v / |A⁻¹m_v|, m_u the vector before the last solve and `scale` its
    /// |A⁻¹u|; false where a norm is 0 or not finite.
    bool inverse_iteration(int passes, double& scale);
    /// The kept modes L: the beam modes whose poles (the damped ones, or with `undamped` the
    /// undamped ±iΩ_i) lie within a quarter of |s| of s and, where max_step > 0, within
    /// kKeptSteps max_step of it.
    void keep_near(cd s, bool undamped, double max_step);
    /// A(iω) with every damping left out into m_Ar and, with `derivative`, dA/dω into m_Apr
    /// (the kept modes L set by the caller); 1/D_i and its ω-derivative per beam mode into m_w.
    void eval_undamped(double w, bool derivative);
    void set_poles();  // m_si, and the scratch sized, from the damping
    int m_m = 0, m_n = 0;
    Eigen::ArrayXd m_Om2, m_c1, m_zeta, m_Om, m_phip;  // per beam mode
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m_phi;  // (m, n) φ_i(x_r)
    Eigen::ArrayXd m_mass, m_k, m_c;                   // per item
    // zeros (n, m), swapped with m_c1 and m_c while undamped_root uses frozen_root
    Eigen::ArrayXd m_no_damping_n, m_no_damping_m;
    std::vector<cd> m_si;                              // the beam poles, for near()
    std::vector<int> m_L;
    // scratch, sized once: Re, Im of 1/D_i, then of d(1/D_i)/ds, of every beam mode (n each,
    // 0 for the kept ones)
    std::vector<double> m_w;
    mutable std::vector<double> m_y;  // scratch of derivative_form: Re, Im of φ_iᵀ v (n each)
    // of size K, kept from pole to pole
    Reusable<Eigen::MatrixXcd> m_A, m_Ap;
    Reusable<Eigen::VectorXcd> m_b, m_v, m_u, m_diag_p;  // m_diag_p: the diagonal part of A'
    Reusable<Eigen::VectorXcd> m_diag, m_r;               // the diagonal part of A; scratch
    // polish_item_entries(): the items solved (ascending), their block of A and its LU, and
    // the right-hand side
    std::vector<int> m_polish_index;
    SmallLU::Matrix m_polish_lu_matrix;
    SmallLU m_polish_lu;
    Reusable<Eigen::VectorXcd> m_polish_rhs;
    SmallLU m_lu;
    Reusable<Eigen::MatrixXd> m_Ar, m_Apr;  // undamped_root(): A(iω), dA/dω
    Reusable<Eigen::VectorXd> m_vr, m_ur, m_diag_pr;
    SmallLUOf<double> m_lur;
    Eigen::MatrixXd m_T;                                       // undamped_count(): T(iω), m x m
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> m_inertia;  // and its eigenvalues
    // factor_block(): the block's items, per item its diagonal entry 1/A_rr of A at the shift
    // and whether it is in the block; the block's matrix (its LU in m_lu); scratch
    std::vector<int> m_block_items;
    std::vector<cd> m_inv_t;
    std::vector<char> m_in_block;
    std::vector<double> m_ratio, m_wabs;
    std::vector<int> m_rank;
    Reusable<Eigen::MatrixXcd> m_P;
    mutable Reusable<Eigen::VectorXcd> m_xb;
    bool m_block = false;  // frozen_root's shift is the block (shift_solve)
    int m_block_roots = 0;
    bool m_block_allowed = true;
    cd m_root = 0.0;  // the root the last root() call found
    bool m_null_ready = false;  // m_v is the null vector at m_root (frozen_root found it)
};

}  // namespace beamequip::detail

namespace beamequip {
// The pole model's entry points (poles.hpp) for a caller that holds the characteristic's inputs.
struct PoleModel;
/// refine_poles() (poles.hpp) with a characteristic matrix prepared by the caller.
bool refine_poles(detail::Characteristic& ch, PoleModel& model,
                  const std::vector<Eigen::Index>& which);
/// first_order_pole_model() (poles.hpp) into `out`, with the load's mode shapes
/// phi_p = φ_i(x_p) (n) computed by the caller, who also builds the characteristic matrix from
/// them. Every member of `out` is written, in its own storage; the model's other buffers are
/// kept per thread, so a repeated call for a system of one size allocates nothing (but in the
/// block eigen-solve of a Ritz group of more than two modes).
void first_order_pole_model(const System& system, const Point& x_p, const Eigen::VectorXd& phi_p,
                            double tuning_threshold, bool all_rows, PoleModel& out);
}  // namespace beamequip
