#pragma once
/// \file system.hpp
/// The combined equipment–structure system and its matrices M̄, C̄, K̄ of Eq. 1.6.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "beamequip/equipment.hpp"
#include "beamequip/load.hpp"
#include "beamequip/point.hpp"
#include "beamequip/structure.hpp"

namespace beamequip {

/// A primary structure (a Beam, a ModalStructure) + m equipment items in n of its modes.
///
/// Unknowns Y = (u_1..u_m, U_1..U_n): u_r is the displacement of item r relative to the fixed
/// supports, U_i the modal coordinate of mode i of the structure (a "beam mode" in the
/// paper's terms). Everything downstream reads the structure through the frequencies
/// Omega_i, the modal damping ratios zeta_i and the shapes at the items and the load point.
/// Immutable after construction.
class System {
public:
    /// \param structure           the primary structure (copied: Structure::clone)
    /// \param equipment           items (may be empty); each x_r a point of the structure
    /// \param n_modes             number n of modes retained, in [1, structure.mode_count()]
    /// \param beam_damping_ratio  modal damping ratio of every mode [-], >= 0 (paper: 0); must
    ///                            be 0 when the structure has damping ratios of its own
    ///                            (a ModalStructure given damping_ratios)
    /// \throws InvalidArgument naming the parameter ("equipment[0].x", "n_modes", ...)
    System(const Structure& structure, std::vector<Equipment> equipment, int n_modes,
           double beam_damping_ratio = 0.0);
    /// The same sharing `structure` (no copy).
    System(std::shared_ptr<const Structure> structure, std::vector<Equipment> equipment,
           int n_modes, double beam_damping_ratio = 0.0);

    /// The primary structure.
    const Structure& structure() const { return *m_structure; }
    /// The primary structure, shared (for building related systems without a copy).
    const std::shared_ptr<const Structure>& shared_structure() const { return m_structure; }
    const std::vector<Equipment>& equipment() const { return m_equipment; }
    int n_modes() const { return m_n; }
    int n_equipment() const { return static_cast<int>(m_equipment.size()); }
    int n_dof() const { return m_n + n_equipment(); }
    /// The uniform damping ratio given to the constructor [-] (0 when the structure's own
    /// damping_ratios apply).
    double beam_damping_ratio() const { return m_beam_damping_ratio; }
    /// zeta_1..zeta_n, the modal damping ratio of each retained mode [-]: the structure's own
    /// (Structure::damping_ratios) or else beam_damping_ratio for every mode.
    const Eigen::VectorXd& damping_ratios() const { return m_zeta; }
    /// The parameter a modal damping ratio was given as, for messages: "beam_damping_ratio",
    /// or "damping_ratios[i]" (0-based) when the structure's own apply.
    std::string damping_parameter(int i) const;

    /// Mass matrix M̄ = diag(m_r, I) (Eq. 1.6) [mass].
    const Eigen::MatrixXd& M() const { return m_M; }
    /// Damping matrix C̄ (Eq. 1.6) [force * time / length].
    const Eigen::MatrixXd& C() const { return m_C; }
    /// Stiffness matrix K̄ (Eq. 1.6) [force / length].
    const Eigen::MatrixXd& K() const { return m_K; }
    /// Diagonal of M̄.
    const Eigen::VectorXd& mass_diagonal() const { return m_mdiag; }
    /// Natural frequencies Omega_1..Omega_n of the structure [rad/s].
    const Eigen::VectorXd& beam_frequencies() const { return m_Omega; }
    /// Phi(r, i) = phi_i(x_r), the structure's modes at the items [1/sqrt(mass)].
    const Eigen::MatrixXd& mode_shapes_at_items() const { return m_phi; }

    /// P / p(t) = (0, ..., 0, phi_1(x_p), ..., phi_n(x_p)) (Eq. 1.6); x_p a point of the
    /// structure (parameter "x_p").
    Eigen::VectorXd load_vector(const Point& x_p) const;
    /// The load's mode shapes phi_i(x_p), i = 1..n (the beam rows of load_vector), into `out`
    /// (its storage reused); the same check of x_p.
    void load_shapes(const Point& x_p, Eigen::VectorXd& out) const;
    /// load_shapes(x_p, out) into a new vector.
    Eigen::VectorXd load_shapes(const Point& x_p) const;

private:
    void assemble();
    std::shared_ptr<const Structure> m_structure;
    std::vector<Equipment> m_equipment;
    int m_n;
    double m_beam_damping_ratio;
    bool m_own_damping = false;
    Eigen::MatrixXd m_M, m_C, m_K, m_phi;
    Eigen::VectorXd m_mdiag, m_Omega, m_zeta;
};

}  // namespace beamequip
