#pragma once
/// \file validate.hpp
/// Input checks at the boundary of the core. Every failure throws
/// std::invalid_argument with the message "<name> must be <requirement>, got <value>",
/// which pybind11 turns into a Python ValueError.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace beamequip {

/// Format a number the way every error message of the project does (%.6g).
std::string format_value(double v);

/// Throw std::invalid_argument("<name> must be <requirement>, got <value>").
[[noreturn]] void fail(const std::string& name, const std::string& requirement, double value);
[[noreturn]] void fail(const std::string& name, const std::string& requirement,
                       const std::string& value);

/// Require a finite value.
void require_finite(const std::string& name, double v);
/// Require a finite value > 0.
void require_positive(const std::string& name, double v);
/// Require a finite value >= 0.
void require_non_negative(const std::string& name, double v);
/// Require a finite value in the closed interval [lo, hi].
void require_in_beam(const std::string& name, double x, double length);

}  // namespace beamequip
