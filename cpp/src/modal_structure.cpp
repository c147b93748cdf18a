#include "beamequip/modal_structure.hpp"

#include <cmath>

#include "beamequip/validate.hpp"

namespace beamequip {

namespace {
std::string at(const std::string& name, Eigen::Index k) {
    return name + "[" + std::to_string(k) + "]";
}
}  // namespace

ModalStructure::ModalStructure(Eigen::VectorXd frequencies, std::vector<NamedShapes> points,
                               std::optional<Eigen::VectorXd> damping_ratios)
    : m_Omega(std::move(frequencies)), m_zeta(std::move(damping_ratios)) {
    const Eigen::Index n = m_Omega.size();
    if (n < 1) fail("frequencies", "a non-empty array", "an empty array");
    for (Eigen::Index i = 0; i < n; ++i) {
        require_positive(at("frequencies", i), m_Omega[i]);
        if (i > 0 && m_Omega[i] < m_Omega[i - 1]) {
            fail(at("frequencies", i),
                 "ascending (>= frequencies[" + std::to_string(i - 1) +
                     "] = " + format_value(m_Omega[i - 1]) + ")",
                 m_Omega[i]);
        }
    }
    if (points.empty()) fail("points", "a non-empty mapping of names to shapes", "no points");
    m_shapes.resize(static_cast<Eigen::Index>(points.size()), n);
    for (std::size_t k = 0; k < points.size(); ++k) {
        const std::string& name = points[k].first;
        const std::string where = "points['" + name + "']";
        if (name.empty()) fail("points", "named by non-empty strings", "''");
        if (m_index.count(name)) fail("points", "named each once", "'" + name + "' twice");
        const Eigen::VectorXd& phi = points[k].second;
        if (phi.size() != n) {
            fail(where,
                 "of length " + std::to_string(n) + " (one value per frequency)",
                 "length " + std::to_string(phi.size()));
        }
        for (Eigen::Index i = 0; i < n; ++i) require_finite(at(where, i), phi[i]);
        m_index.emplace(name, static_cast<int>(k));
        m_names.push_back(name);
        m_shapes.row(static_cast<Eigen::Index>(k)) = phi.transpose();
    }
    // one scale for every mode: mass-normalized modes of one structure share an order of
    // magnitude, and a mode that is 1e-8 of it at a point does not couple there (per mode, a
    // mode that happens to be still at every point given would have no scale at all)
    m_amp = m_shapes.cwiseAbs().maxCoeff();
    if (m_zeta) {
        if (m_zeta->size() != n) {
            fail("damping_ratios",
                 "of length " + std::to_string(n) + " (one value per frequency)",
                 "length " + std::to_string(m_zeta->size()));
        }
        for (Eigen::Index i = 0; i < n; ++i) {
            require_non_negative(at("damping_ratios", i), (*m_zeta)[i]);
        }
    }
}

double ModalStructure::frequency(int i) const {
    require_mode("i", i);
    return m_Omega[i - 1];
}

Eigen::VectorXd ModalStructure::frequencies(int n) const {
    require_mode("n", n);
    return m_Omega.head(n);
}

int ModalStructure::index_of(const char* name, const Point& p) const {
    check_point(name, p);
    return m_index.at(p.name());
}

double ModalStructure::mode_shape(int i, const Point& p) const {
    require_mode("i", i);
    return m_shapes(index_of("x", p), i - 1);
}

Eigen::VectorXd ModalStructure::mode_shapes(int n, const Point& p) const {
    Eigen::VectorXd phi;
    mode_shapes_into(n, p, phi);
    return phi;
}

void ModalStructure::mode_shapes_into(int n, const Point& p, Eigen::VectorXd& out) const {
    require_mode("n", n);
    out = m_shapes.row(index_of("x", p)).head(n).transpose();
}

double ModalStructure::mode_amplitude(int i) const {
    require_mode("i", i);
    return m_amp;
}

std::optional<Eigen::VectorXd> ModalStructure::damping_ratios(int n) const {
    require_mode("n", n);
    if (!m_zeta) return std::nullopt;
    return Eigen::VectorXd(m_zeta->head(n));
}

void ModalStructure::check_point(const std::string& name, const Point& p, int item) const {
    if (p.is_named() && m_index.count(p.name())) return;
    std::string listed;  // the first eight names, then how many there are
    for (std::size_t k = 0; k < m_names.size() && k < 8; ++k) {
        listed += (k ? ", '" : "'") + m_names[k] + "'";
    }
    if (m_names.size() > 8) listed += ", ... (" + std::to_string(m_names.size()) + " in all)";
    fail_item(item, name, "one of the structure's points " + listed, p.to_string());
}

std::shared_ptr<const Structure> ModalStructure::clone() const {
    return std::make_shared<ModalStructure>(*this);
}

}  // namespace beamequip
