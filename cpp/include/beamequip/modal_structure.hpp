#pragma once
/// \file modal_structure.hpp
/// Any primary structure given by its modes: the natural frequencies, the mass-normalized mode
/// shapes at named points (where items and loads attach) and, optionally, modal damping
/// ratios — what an FE model's eigen-solution gives (docs/derivation.md, Part V §4).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "beamequip/structure.hpp"

namespace beamequip {

/// A structure by its modal data. Items and loads attach to its points by name.
class ModalStructure final : public Structure {
public:
    /// A point's name and the shapes (phi_1, ..., phi_n) there [1/sqrt(mass)].
    using NamedShapes = std::pair<std::string, Eigen::VectorXd>;

    /// \param frequencies     Omega_1..Omega_n [rad/s], n >= 1, positive, finite, ascending
    ///                        (equal neighbours allowed: repeated modes of a symmetric model)
    /// \param points          the points in order, each a non-empty name used once and its n
    ///                        mass-normalized shape values (Phi^T M Phi = I in the units of
    ///                        the items' masses), finite
    /// \param damping_ratios  zeta_1..zeta_n [-], each >= 0 and finite; empty: the structure
    ///                        gives none (the System's uniform beam_damping_ratio applies)
    /// \throws InvalidArgument naming the parameter ("frequencies[2]", "points['A']",
    ///         "damping_ratios") for a bad value or a wrong length
    ModalStructure(Eigen::VectorXd frequencies, std::vector<NamedShapes> points,
                   std::optional<Eigen::VectorXd> damping_ratios = std::nullopt);

    /// n: the modes given.
    int mode_count() const override { return static_cast<int>(m_Omega.size()); }
    double frequency(int i) const override;
    Eigen::VectorXd frequencies(int n) const override;
    /// phi_i at the named point p.
    double mode_shape(int i, const Point& p) const override;
    Eigen::VectorXd mode_shapes(int n, const Point& p) const override;
    void mode_shapes_into(int n, const Point& p, Eigen::VectorXd& out) const override;
    /// The largest |phi| over every mode and point given, the same for every mode (the modes
    /// of one structure, mass-normalized, share an order of magnitude; a mode still at every
    /// point given has no scale of its own).
    double mode_amplitude(int i) const override;
    std::optional<Eigen::VectorXd> damping_ratios(int n) const override;
    /// One of the point names; a coordinate is refused ("x must be one of the points ...").
    void check_point(const std::string& name, const Point& p, int item = -1) const override;
    std::shared_ptr<const Structure> clone() const override;

    /// Every frequency given [rad/s].
    const Eigen::VectorXd& all_frequencies() const { return m_Omega; }
    /// The point names, in the order given.
    const std::vector<std::string>& point_names() const { return m_names; }
    /// The shapes at the points: row k is point_names()[k], column i - 1 mode i (n_points, n).
    const Eigen::MatrixXd& shapes() const { return m_shapes; }
    /// The damping ratios given, if any.
    const std::optional<Eigen::VectorXd>& all_damping_ratios() const { return m_zeta; }

private:
    int index_of(const char* name, const Point& p) const;
    Eigen::VectorXd m_Omega;
    std::vector<std::string> m_names;
    std::unordered_map<std::string, int> m_index;
    Eigen::MatrixXd m_shapes;
    double m_amp = 0.0;
    std::optional<Eigen::VectorXd> m_zeta;
};

}  // namespace beamequip
