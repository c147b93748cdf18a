#pragma once
/// \file system.hpp
/// The combined equipment–beam system and its matrices M̄, C̄, K̄ of Eq. 1.6.

#include <Eigen/Core>
#include <vector>

#include "beamequip/beam.hpp"
#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"

namespace beamequip {

/// Beam + m equipment items in n beam modal coordinates.
///
/// Unknowns Y = (u_1..u_m, U_1..U_n): u_r is the displacement of item r relative to the fixed
/// supports, U_i the modal coordinate of beam mode i. Immutable after construction.
class System {
public:
    /// \param beam                the beam
    /// \param equipment           items (may be empty); each x_r must lie in [0, L]
    /// \param n_modes             number n of beam modes retained, >= 1
    /// \param beam_damping_ratio  modal damping ratio of every beam mode [-], >= 0 (paper: 0)
    System(Beam beam, std::vector<Equipment> equipment, int n_modes,
           double beam_damping_ratio = 0.0);

    const Beam& beam() const { return m_beam; }
    const std::vector<Equipment>& equipment() const { return m_equipment; }
    int n_modes() const { return m_n; }
    int n_equipment() const { return static_cast<int>(m_equipment.size()); }
    int n_dof() const { return m_n + n_equipment(); }
    double beam_damping_ratio() const { return m_beam_damping_ratio; }

    /// Mass matrix M̄ = diag(m_r, I) (Eq. 1.6) [mass].
    const Eigen::MatrixXd& M() const { return m_M; }
    /// Damping matrix C̄ (Eq. 1.6) [force * time / length].
    const Eigen::MatrixXd& C() const { return m_C; }
    /// Stiffness matrix K̄ (Eq. 1.6) [force / length].
    const Eigen::MatrixXd& K() const { return m_K; }
    /// Diagonal of M̄.
    const Eigen::VectorXd& mass_diagonal() const { return m_mdiag; }
    /// Beam natural frequencies Omega_1..Omega_n [rad/s].
    const Eigen::VectorXd& beam_frequencies() const { return m_Omega; }
    /// Phi(r, i) = phi_i(x_r), the beam modes at the items [1/sqrt(mass)].
    const Eigen::MatrixXd& mode_shapes_at_items() const { return m_phi; }

    /// P / p(t) = (0, ..., 0, phi_1(x_p), ..., phi_n(x_p)) (Eq. 1.6); x_p in [0, L].
    Eigen::VectorXd load_vector(double x_p) const;

private:
    Beam m_beam;
    std::vector<Equipment> m_equipment;
    int m_n;
    double m_beam_damping_ratio;
    Eigen::MatrixXd m_M, m_C, m_K, m_phi;
    Eigen::VectorXd m_mdiag, m_Omega;
};

}  // namespace beamequip
