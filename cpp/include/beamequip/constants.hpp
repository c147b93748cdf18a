#pragma once
/// \file constants.hpp
/// Every number the core's rules are built on, each defined once. The Python bindings expose
/// them as beamequip._core attributes (DEFAULT_TUNING_THRESHOLD, ...); the NumPy twin has the
/// same values in beamequip/reference/_constants.py (tests hold the two equal).

namespace beamequip {

/// pi, to the precision of a double.
constexpr double kPi = 3.14159265358979323846;

/// |phi_i| at or below this times the mode's amplitude counts as a node of mode i (on the simply
/// supported beam |sin(i pi x / L)| <= 1e-8): no coupling there. The one rule is
/// Structure::is_node; every test of a node goes through it.
constexpr double kNodeTolerance = 1e-8;

/// Default tuning threshold tau: item r and beam mode i are tuned when
/// |alpha_ri| <= tau gamma_ri^{1/2} (§3.1). At the switch the detuned formulas miss the pair's
/// own level shift, a relative frequency error of about gamma^{1/2}/(4 tau) (within the
/// paper's "about 3%" for gamma <= 0.1 needs tau >= 2.64); the switch's mode-shape error is
/// about 1/(64 tau^6) = 2e-5 at tau = 3 (docs/derivation.md (Part II) §5).
constexpr double kDefaultTuningThreshold = 3.0;

/// Largest |alpha| ever treated as tuned: 6 - 4 sqrt(2) = 0.343, i.e. omega/Omega_l within
/// (1/sqrt(2), sqrt(2)) (docs/derivation.md (Part II) §4). The literal is sqrt(2) rounded to
/// the nearest double, so the value equals 6.0 - 4.0 * std::sqrt(2.0) bit for bit (and the
/// twin's ALPHA_MAX).
constexpr double kAlphaMax = 6.0 - 4.0 * 1.41421356237309504880;

/// Largest effective mass ratio the validation tables cover (Tables 1-2: gamma <= 0.1, where
/// the tuned frequency errors reach 3.2% (mode 1) and 7.4% (mode 3)).
constexpr double kValidatedMassRatio = 0.1;

/// Largest damping ratio of an item tuned to a beam mode at which the first-order closed form is
/// checked: on the paper's beam it is within 3.4 % of the exact peak up to 0.1 and 15 % low at
/// 0.2 (`python bench/envelope_checks.py damping`), the first-order model taking damping as
/// small beside the pair's coupling. Beyond it the advisory W8.
constexpr double kValidatedDamping = 0.1;

/// Steps per period below which a mode counts as under-resolved: 20 steps keep Newmark's period
/// error (omega dt)^2/12 below 0.8% and the sampling loss of a peak, 1 - cos(pi/20), at 1.2%.
constexpr double kStepsPerPeriod = 20.0;

/// Largest eigenvalue spread lambda_max/lambda_min exact_modes() accepts: the solver fixes a
/// shape to eps lambda_max / gap, eps * 1e12 = 2e-4, so the lowest mode's shape keeps about
/// four correct digits (its frequency, a Rayleigh quotient, keeps more: derivation Part I §2).
constexpr double kMaxEigenvalueSpread = 1e12;

/// The beam modes worth retaining reach this multiple of the highest item frequency and of
/// 2 pi / t_rise of the load (the truncation rule of advice.hpp and of required_n_modes): the
/// omitted modes then respond quasi-statically to the items and the load.
constexpr double kTruncationFactor = 3.0;

// ---- the envelope estimate (docs/derivation.md (Part IV))

/// Default share of the estimate that the poles left out of the envelope's phased sum may carry
/// (their bound, Part IV §4): 1 %, so that the estimate is within 2 % of the exact peak (the
/// bound counts first-order residues twice).
constexpr double kEnvelopeTolerance = 0.01;

/// An envelope estimate whose own diagnostics allow an error above this share (poles left out
/// beyond it, a pole that could not be refined) comes with an AccuracyWarning (rule W5).
constexpr double kEnvelopeWarning = 0.10;

/// The §4 estimate (method "spectrum") is flagged where it differs from the envelope estimate
/// by more than this share (rule W6): the paper's formula is then off by about as much.
constexpr double kSpectrumGuard = 0.15;

/// Two first-order modes are solved as one damped Rayleigh-Ritz group when their coupling
/// exceeds this share of their eigenvalue gap, |K_ab - lambda M_ab| + omega |C_ab| >
/// kGroupCoupling |lambda_a - lambda_b|; below it the coupling moves each pole by about its
/// square (second order), which the refinement removes where it matters (Part IV §2).
constexpr double kGroupCoupling = 0.1;

/// An item is at resonance with a pole s when |m s^2 + kappa(s)| < kResonant |kappa(s)|
/// (kappa = k + c s: the pole's frequency within about 15 % of the item's); away from it the
/// item's row of the mode follows from the beam's rows by the item's own equation (Part IV §2).
constexpr double kResonant = 0.3;

/// A pole of a beam mode left out of the envelope's sum is made exact before it is judged
/// negligible when its first-order bound exceeds tolerance / kFirstOrderMargin of the estimate
/// (a pole of an item's mode always is: its first-order residues were up to 2543 times too
/// small, Part IV §3). A beam mode's first-order residues can be off by more than 8 (up to 58
/// times too small): on random systems the margin then left such a pole out carrying 0.35 % to
/// 0.91 % of the item's largest modal term, in 3 of 66 183 pole–item pairs, the estimate's
/// error staying within 0.23 % (bench/envelope_checks.py margin; docs/performance.md).
constexpr double kFirstOrderMargin = 8.0;

/// An item takes part in a mode when its mass-weighted entry |m_r^{1/2} psi_r| is at least this
/// share of the mode's largest: it then keeps its cluster row near resonance (Part IV §2.2).
constexpr double kParticipation = 0.3;

/// A pole is dominant at the peak when it carries at least this share of u_r there.
constexpr double kDominantShare = 0.05;

/// Two roots closer than this (relative) are one: a refinement that lands on a pole refined
/// before has converged to the wrong root.
constexpr double kSameRoot = 1e-9;

/// A root refined by Newton's method is converged once its step is below kRootAccuracy |s|
/// (and, earlier, once the error its quadratic convergence leaves is).
constexpr double kRootAccuracy = 1e-14;

/// A summed pole within kNearDouble |s_j| of another pole (or of its conjugate) whose term
/// exceeds kCancellation times the item's estimate is one of a nearly double pair whose
/// residues cancel (a damped tuned pair near its exceptional point): the refined model's
/// residues lose their digits there, and the envelope estimate takes the exact model
/// (Part IV §5). Near the exceptional point of the paper's pair (γ = 0.01) the refined model was
/// 0.5 % off at a relative pole distance of 2.5e-6 and 5.7 % at 1.5e-6, within 0.03 % of the
/// exact model from 4.5e-6 on (`python bench/envelope_checks.py limits`; its errors at 7e41b02,
/// before the rule): the rule takes the exact model from 1e-3 in, some 400 times farther out
/// than the first error above 0.1 %.
constexpr double kNearDouble = 1e-3;
constexpr double kCancellation = 100.0;

/// A summed beam-mode pole within kUncoupled |s| of the mode's uncoupled pole, carrying at least
/// the tolerance of the estimate: the items all but uncoupled from the mode (an item within a
/// few 1e-6 L of a support), whose refined residue is then unreliable; the envelope estimate
/// takes the exact model (Part IV §5). In the three such systems found (`python
/// bench/envelope_checks.py limits`) the refined residues failed at distances of 1.4e-12 to
/// 4.0e-9 and held up to 9.2e-9; 1e-7 keeps a margin of 25 over the largest failure.
constexpr double kUncoupled = 1e-7;

/// The polish of the exact solution's complex modes (docs/derivation.md, Part I §4, "Weakly
/// coupled items"): each entry of a mode off its own resonance is solved from its row of
/// Eq. 1.6, where its denominator is at least kPolishSeparation of the sum of its terms'
/// magnitudes. The row then passes the relative error of what it is solved from on amplified by
/// at most 1 / kPolishSeparation, which leaves the entry good to ~1e-13 however small it is. The
/// entries nearer resonance, and always the nearest (the mode's carrier), are kept. A detuning
/// of 0.1 % between two items (items tuned to each other) is still solved, so that neither's
/// round-off swamps the other's tiny entry in its mode.
constexpr double kPolishSeparation = 1e-3;
/// The polish may move an entry by at most kPolishAcceptance of the mode's largest. The dense
/// solution is good to about eps ω_max / (relative gap) of it, at most ~1e-10 within the
/// eigenvalue spread exact_modes accepts (kMaxEigenvalueSpread) for gaps above 1e-2. A larger
/// move is a solve that went astray (the solved items' system nearly singular: another pole
/// at s), and the dense vector is kept.
constexpr double kPolishAcceptance = 1e-8;
/// Within β x ≤ kNearClampedEnd of a clamped end a beam's mode shape is taken by its series,
/// cosh t − cos t − σ(sinh t − sin t) = 2 Σ_k [t^{4k+2}/(4k+2)! − σ t^{4k+3}/(4k+3)!], t = β x
/// (docs/derivation.md, Part V §3): the exponential form is there a difference of terms of
/// order 1 for a value of order t², good to eps / t² relative only (1e-5 for an item 1e-6 L from
/// the end). At t = 1 that form is good to about 3e-16 and five pairs of the series leave
/// t^22 / 22! (2e-21 of the first term): the two meet to round-off.
constexpr double kNearClampedEnd = 1.0;
/// Within β (L − x) ≤ kNearPinnedEnd of the pinned end x = L of a clamped–pinned beam its mode
/// shape is taken in the form about that end, A sin t + B sinh t, t = β (L − x), with
/// A = −(sin z + σ cos z), B = −2b (docs/derivation.md, Part V §3): both terms are of order t
/// there, where the exponential form is a difference of terms of order 1 good to eps / t
/// relative only (2e-10 for an item 1e-6 L from the end). B, of order e^{−z}, holds only an
/// absolute eps, which B sinh t passes on as about eps t: a few eps of φ up to t = 1, where
/// the exponential form is good to about 3e-16 (the two meet to round-off).
constexpr double kNearPinnedEnd = 1.0;

/// The most steps of dt a time grid may take (Newmark, the exact method's samples): the count
/// and the samples t_0 ... t_n are ints. Beyond it the count overflowed and the peaks came out
/// 0 without a word; t_end ≤ kMaxSteps dt is required instead.
constexpr int kMaxSteps = 2147483646;
/// The largest count the Python API takes (modes, segments, a mode number): it is an int in
/// the core. A larger integer is refused naming its parameter (2**63 failed in the conversion
/// with pybind11's "Unable to cast", and the twin returned an empty array).
constexpr int kMaxCount = 1000000000;
/// A complex mode is taken as nearly defective below this condition,
/// |a| / (2 |s| Σ_k M̄_kk |y_k|²) with a = yᵀ (2 s M̄ + C̄) y (1 for an undamped mode, 0 at an
/// exceptional point; for the modes of the exact propagator's structured set-up it is their
/// rcond). The exact propagator then takes its dense form where the set-up's worst mode is below
/// it, and no nearly defective mode takes the polish or the symmetric normalization: near an
/// exceptional point a vanishes and the pair's residues, which cancel, lose their digits in it,
/// and the dense eigenvectors' own load factors keep them.
constexpr double kModalConditionFloor = 1e-4;

/// How many sets of poles a pole that found no root of its own tries in turn: its Ritz group,
/// then that grown by the group of the nearest pole outside it, and so on (docs/derivation.md,
/// Part IV §2, "Roots near a group"). Each set's searches cost more than the last's (a search
/// per pole not yet exact, the set's roots divided out); past the last, the exact model is
/// taken.
constexpr int kRefineRegions = 4;

}  // namespace beamequip
