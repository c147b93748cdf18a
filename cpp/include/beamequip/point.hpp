#pragma once
/// \file point.hpp
/// Where an item or a load sits on the primary structure: a coordinate x along a Beam, or a
/// named point of a ModalStructure (the points an FE model gives its mode shapes at).

#include <string>
#include <utility>

namespace beamequip {

/// A point of the primary structure: a coordinate along a beam [length] or a point's name.
///
/// Implicit from a number (a coordinate) and from a string (a name), so that
/// Equipment(m, k, c, 60.0) and Equipment(m, k, c, "A") both read as the paper writes them.
/// Which kind a structure accepts is the structure's rule (Structure::check_point).
class Point {
public:
    /// The coordinate 0.
    Point() = default;
    /// A coordinate along a beam [length].
    Point(double x) : m_x(x) {}  // NOLINT(google-explicit-constructor): a point is its x
    /// A named point of a ModalStructure.
    Point(std::string name) : m_name(std::move(name)), m_named(true) {}  // NOLINT
    /// A named point of a ModalStructure.
    Point(const char* name) : Point(std::string(name)) {}  // NOLINT

    /// true for a named point, false for a coordinate.
    bool is_named() const { return m_named; }
    /// The coordinate [length] (0 for a named point).
    double coordinate() const { return m_x; }
    /// The name ("" for a coordinate).
    const std::string& name() const { return m_name; }
    /// The point as every message shows it: the coordinate as %.6g, a name quoted ('A').
    std::string to_string() const;

    bool operator==(const Point& o) const {
        return m_named == o.m_named && (m_named ? m_name == o.m_name : m_x == o.m_x);
    }
    bool operator!=(const Point& o) const { return !(*this == o); }

private:
    double m_x = 0.0;
    std::string m_name;
    bool m_named = false;
};

}  // namespace beamequip
