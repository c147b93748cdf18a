#pragma once
/// \file spectrum.hpp
/// Response spectra of an impact force (paper §4): peaks of the unit-mass oscillator
/// x'' + 2 xi w x' + w^2 x = p(t) from rest, exact for piecewise-linear p.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "beamequip/load.hpp"

namespace beamequip {

/// Peaks of one oscillator under one load.
struct OscillatorPeaks {
    double displacement = 0.0;           ///< max |x| over t >= 0 [force * time^2 / mass = length * mass / mass]
    double velocity = 0.0;               ///< max |x'| over t >= 0
    double residual_displacement = 0.0;  ///< max |x| over t >= t_last (free vibration)
    double residual_velocity = 0.0;      ///< max |x'| over t >= t_last
};

/// Exact peaks of x'' + 2 xi w x' + w^2 x = p(t), x(0) = x'(0) = 0, for the piecewise-linear
/// load. Each linear piece is solved in closed form; inside a piece the extrema of x' lie at
/// the roots of x'' (closed form, spaced pi/w_d), so x' is monotone between them and each root
/// of x' (an extremum of x) is bracketed and found by safeguarded Newton to round-off. After
/// the last knot the free vibration's first extremum is found in closed form.
/// \param omega          w [rad/s], > 0
/// \param damping_ratio  xi, in [0, 1)
OscillatorPeaks oscillator_peaks(const ImpactLoad& load, double omega, double damping_ratio);

/// A load prepared for many oscillators: its knots with the collinear interior ones merged
/// (the same piecewise-linear function in fewer pieces), each piece's slope, and the distinct
/// piece lengths (a sampled record has a few), whose exact maps each oscillator computes once.
class PreparedLoad {
public:
    /// Most distinct piece lengths tabled per oscillator (more: each piece on its own).
    static constexpr std::size_t kMaxSteps = 32;
    /// Knot (t, p) and, for every knot but the first, the piece that ends there.
    struct Knot {
        double t, p;
        double slope;  ///< (p_k - p_{k-1}) / (t_k - t_{k-1})
        int step;      ///< index of t_k - t_{k-1} among the distinct lengths
    };
    explicit PreparedLoad(const ImpactLoad& load);
    /// Prepare another load, as the constructor does, in this object's storage (no allocation
    /// for a load of no more knots than the last).
    void assign(const ImpactLoad& load);
    /// As oscillator_peaks(); with `velocity` false the velocity peaks are left 0 (cheaper).
    /// No heap allocation.
    OscillatorPeaks peaks(double omega, double damping_ratio, bool velocity = true) const;
    std::size_t n_pieces() const { return m_knots.size() - 1; }
    const std::vector<Knot>& knots() const { return m_knots; }
    /// The distinct piece lengths (Knot::step indexes them); empty if there are more than
    /// kMaxSteps or fewer than 8 pieces per length (then each piece is solved on its own).
    const std::vector<double>& steps() const { return m_steps; }

private:
    std::vector<Knot> m_knots;
    std::vector<double> m_steps;  // distinct piece lengths; empty: more than kMaxSteps
};

/// Response spectrum over an array of frequencies.
struct ResponseSpectrum {
    Eigen::VectorXd omega;  ///< w [rad/s]
    Eigen::VectorXd SD;     ///< spectral displacement max |x| [force * s^2 per unit mass]
    Eigen::VectorXd SV;     ///< relative velocity max |x'|
    Eigen::VectorXd PSV;    ///< pseudo-velocity w SD
    Eigen::VectorXd PSA;    ///< pseudo-acceleration w^2 SD
    double damping_ratio = 0.0;
    bool residual = false;  ///< true: peaks of the free vibration after the load only
};

/// SD, SV, PSV, PSA of `load` for every frequency in `omega` (non-empty, each > 0), the
/// oscillators shared among `threads` threads (>= 0; 0: all hardware threads; the result does
/// not depend on it).
ResponseSpectrum response_spectrum(const ImpactLoad& load, const Eigen::VectorXd& omega,
                                   double damping_ratio, bool residual = false, int threads = 1);

}  // namespace beamequip
