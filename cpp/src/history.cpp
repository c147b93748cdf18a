#include "beamequip/history.hpp"

namespace beamequip {

TimeHistory::TimeHistory(const System& system, Eigen::Index nt, std::string method_)
    : t(nt),
      displacement(nt, system.n_dof()),
      velocity(nt, system.n_dof()),
      acceleration(nt, system.n_dof()),
      item_mode_shapes(system.mode_shapes_at_items()),
      structure(system.shared_structure()),
      method(std::move(method_)) {}

Eigen::MatrixXd TimeHistory::equipment_displacement() const {
    return displacement.leftCols(n_equipment());
}

Eigen::MatrixXd TimeHistory::equipment_relative_displacement() const {
    const int m = n_equipment();
    const Eigen::Index n = displacement.cols() - m;
    return displacement.leftCols(m) - displacement.rightCols(n) * item_mode_shapes.transpose();
}

Eigen::VectorXd TimeHistory::beam_displacement(const Point& x) const {
    const Eigen::Index n = displacement.cols() - n_equipment();
    return displacement.rightCols(n) * structure->mode_shapes(static_cast<int>(n), x);
}

}  // namespace beamequip
