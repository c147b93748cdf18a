#include "beamequip/system.hpp"

#include <string>

#include "beamequip/validate.hpp"

namespace beamequip {

System::System(const Structure& structure, std::vector<Equipment> equipment, int n_modes,
               double beam_damping_ratio)
    : System(structure.clone(), std::move(equipment), n_modes, beam_damping_ratio) {}

System::System(std::shared_ptr<const Structure> structure, std::vector<Equipment> equipment,
               int n_modes, double beam_damping_ratio)
    : m_structure(std::move(structure)),
      m_equipment(std::move(equipment)),
      m_n(n_modes),
      m_beam_damping_ratio(beam_damping_ratio) {
    if (!m_structure) fail("structure", "a Structure", "none");
    if (n_modes < 1) fail("n_modes", ">= 1", static_cast<double>(n_modes));
    if (m_structure->bounded() && n_modes > m_structure->mode_count()) {
        fail("n_modes",
             "<= " + std::to_string(m_structure->mode_count()) + " (the modes the structure has)",
             static_cast<double>(n_modes));
    }
    require_non_negative("beam_damping_ratio", beam_damping_ratio);
    const int m = n_equipment();
    for (int r = 0; r < m; ++r) {
        m_structure->check_point(item_name(r) + ".x", m_equipment[r].x(), r);
    }
    std::optional<Eigen::VectorXd> own = m_structure->damping_ratios(m_n);
    m_own_damping = own.has_value();
    if (m_own_damping && beam_damping_ratio != 0.0) {
        fail("beam_damping_ratio",
             "0 when the structure has damping ratios of its own (its damping_ratios apply)",
             beam_damping_ratio);
    }
    m_zeta = m_own_damping ? *own : Eigen::VectorXd::Constant(m_n, beam_damping_ratio);
    assemble();
}

void System::assemble() {
    const int m = n_equipment();
    const int N = m + m_n;
    m_Omega = m_structure->frequencies(m_n);
    m_phi.resize(m, m_n);
    for (int r = 0; r < m; ++r) {
        m_phi.row(r) = m_structure->mode_shapes(m_n, m_equipment[r].x()).transpose();
    }

    m_mdiag = Eigen::VectorXd::Ones(N);
    m_M = Eigen::MatrixXd::Zero(N, N);
    m_K = Eigen::MatrixXd::Zero(N, N);
    m_C = Eigen::MatrixXd::Zero(N, N);
    for (int i = 0; i < m_n; ++i) {
        m_K(m + i, m + i) = m_Omega[i] * m_Omega[i];
        m_C(m + i, m + i) = 2.0 * m_zeta[i] * m_Omega[i];
    }
    // Each item adds k_r (u_r - y(x_r))^2 / 2 to the potential energy (Eq. 1.2) and the
    // matching dissipation (Eqs. 1.3-1.4): a rank-one block per item.
    for (int r = 0; r < m; ++r) {
        const Equipment& e = m_equipment[r];
        m_mdiag[r] = e.mass();
        const Eigen::VectorXd phi = m_phi.row(r).transpose();
        m_K(r, r) = e.stiffness();
        m_C(r, r) = e.damping();
        m_K.block(m, r, m_n, 1) = -e.stiffness() * phi;
        m_K.block(r, m, 1, m_n) = -e.stiffness() * phi.transpose();
        m_C.block(m, r, m_n, 1) = -e.damping() * phi;
        m_C.block(r, m, 1, m_n) = -e.damping() * phi.transpose();
        m_K.block(m, m, m_n, m_n) += e.stiffness() * phi * phi.transpose();
        m_C.block(m, m, m_n, m_n) += e.damping() * phi * phi.transpose();
    }
    m_M.diagonal() = m_mdiag;
}

std::string System::damping_parameter(int i) const {
    return m_own_damping ? "damping_ratios[" + std::to_string(i) + "]" : "beam_damping_ratio";
}

Eigen::VectorXd System::load_vector(const Point& x_p) const {
    Eigen::VectorXd P = Eigen::VectorXd::Zero(n_dof());
    P.tail(m_n) = load_shapes(x_p);
    return P;
}

Eigen::VectorXd System::load_shapes(const Point& x_p) const {
    Eigen::VectorXd phi;
    load_shapes(x_p, phi);
    return phi;
}

void System::load_shapes(const Point& x_p, Eigen::VectorXd& out) const {
    m_structure->check_point("x_p", x_p);
    m_structure->mode_shapes_into(m_n, x_p, out);
}

}  // namespace beamequip
