#pragma once
/// \file load.hpp
/// The transverse impact force p(t) applied at the point x_p of the structure (paper §1,
/// Eq. 1.3: a coordinate along the beam).

#include <Eigen/Core>
#include <string>
#include <utility>

#include "beamequip/point.hpp"

namespace beamequip {

/// A piecewise-linear force history at a point of the structure.
///
/// Knots (t_k, p_k) with t strictly increasing and t_0 >= 0; p = 0 before t_0 and after
/// t_last, linear in between, so a nonzero p_0 or p_last is a jump. Every solver of the
/// project is exact (or moment-exact, for Newmark) for this class of loads.
class ImpactLoad {
public:
    /// \param times   knot times [time], strictly increasing, times[0] >= 0, size >= 2
    /// \param values  force at the knots [force], finite, same size as times
    /// \param x       load point x_p: a coordinate [length] (checked against [0, L] where
    ///                used) or a point name of a ModalStructure
    /// \param kind    a label for printing ("sampled", "rectangular", ...)
    ImpactLoad(Eigen::VectorXd times, Eigen::VectorXd values, Point x,
               std::string kind = "sampled");

    /// p(t) = amplitude for 0 <= t <= duration, else 0.
    static ImpactLoad rectangular(double amplitude, double duration, const Point& x);
    /// p(t) = amplitude sin(pi t / duration) on [0, duration], as its piecewise-linear
    /// interpolant on n_segments equal segments (interpolation error <= (pi/n)^2/8 * amplitude;
    /// n_segments >= 2: one segment is the zero load).
    static ImpactLoad half_sine(double amplitude, double duration, const Point& x,
                                int n_segments = 256);
    /// Symmetric triangle: 0 at t = 0, amplitude at duration/2, 0 at duration.
    static ImpactLoad triangular(double amplitude, double duration, const Point& x);
    /// Samples (t_k, p_k), linear in between, zero after the last sample.
    static ImpactLoad sampled(const Eigen::VectorXd& times, const Eigen::VectorXd& values,
                              const Point& x);

    const Eigen::VectorXd& times() const { return m_t; }
    const Eigen::VectorXd& values() const { return m_p; }
    /// The load point x_p.
    const Point& x() const { return m_x; }
    const std::string& kind() const { return m_kind; }
    /// Time of the last knot [time]: the load is zero afterwards.
    double duration() const { return m_t[m_t.size() - 1]; }

    /// p(t) [force], right-continuous at the jumps (p(t_last) = p_last, 0 after).
    double evaluate(double t) const;
    /// The linear function (f0 at a, f1 at b) with the same impulse int p dt and first moment
    /// int p (t - a) dt over [a, b] as the load; equal to p(a+), p(b-) if no knot is inside.
    std::pair<double, double> step_moments(double a, double b) const;
    /// Impulse int_a^b p dt [force * time].
    double impulse(double a, double b) const;

private:
    void moments(double a, double b, double& i0, double& i1) const;
    Eigen::VectorXd m_t, m_p;
    Point m_x;
    std::string m_kind;
};

}  // namespace beamequip
