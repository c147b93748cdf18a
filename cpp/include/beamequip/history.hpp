#pragma once
/// \file history.hpp
/// A stored time history of the unknowns Y = (u_1..u_m, U_1..U_n) of Eq. 1.6.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "beamequip/point.hpp"
#include "beamequip/structure.hpp"
#include "beamequip/system.hpp"

namespace beamequip {

/// Time history: rows are time points, columns the unknowns (items first, then beam modes).
struct TimeHistory {
    Eigen::VectorXd t;               ///< times [s]
    Eigen::MatrixXd displacement;    ///< (nt, N): u_r [length], then U_i [sqrt(mass)·length]
    Eigen::MatrixXd velocity;        ///< (nt, N), time derivative of displacement
    Eigen::MatrixXd acceleration;    ///< (nt, N), second time derivative
    /// (nt, N) for "closed_form": 2|sum_j c_j q_j(t)| (green.hpp), the modulus of the analytic
    /// signal whose real part is `displacement`, so never below |displacement|; after the load
    /// it is the exact envelope of the closed-form history. Empty for the other methods.
    Eigen::MatrixXd envelope;
    Eigen::MatrixXd item_mode_shapes;  ///< (m, n): phi_i(x_r) [1/sqrt(mass)]
    std::shared_ptr<const Structure> structure;  ///< the structure, for y(x, t)
    std::string method;              ///< "newmark", "exact", "closed_form"

    /// Allocate a history of nt points for `system`.
    TimeHistory(const System& system, Eigen::Index nt, std::string method);
    TimeHistory() = default;

    int n_equipment() const { return static_cast<int>(item_mode_shapes.rows()); }
    /// u_r(t), (nt, m) [length].
    Eigen::MatrixXd equipment_displacement() const;
    /// u_r(t) - y(x_r, t), the stretch of each item's spring, (nt, m) [length].
    Eigen::MatrixXd equipment_relative_displacement() const;
    /// Deflection of the structure y(x, t) = sum_i phi_i(x) U_i(t) at one of its points (a
    /// coordinate in [0, L] of a beam, a point name of a ModalStructure), (nt,) [length].
    Eigen::VectorXd beam_displacement(const Point& x) const;
};

}  // namespace beamequip
