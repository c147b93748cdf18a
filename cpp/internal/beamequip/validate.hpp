#pragma once
/// \file validate.hpp
/// Input checks at the boundary of the core (internal: not installed). Every failure throws
/// InvalidArgument (errors.hpp) with the message "<name> must be <requirement>, got <value>".

#include <string>
#include <string_view>

#include "beamequip/errors.hpp"
#include "beamequip/point.hpp"

namespace beamequip {

/// Throw InvalidArgument("<name> must be <requirement>, got <value>") for a numeric value.
[[noreturn]] void fail(const std::string& name, const std::string& requirement, double value);
/// The same for a value that is not a number (shown as given: "'foo'", "an empty list").
[[noreturn]] void fail(const std::string& name, const std::string& requirement,
                       const std::string& value);
/// The same for a parameter of equipment item `item` (InvalidArgument::item() = item).
[[noreturn]] void fail_item(int item, const std::string& name, const std::string& requirement,
                            double value);
/// The same for a value that is not a number ("'A'"); item -1: no item.
[[noreturn]] void fail_item(int item, const std::string& name, const std::string& requirement,
                            const std::string& value);

/// Require a finite value. (The name is a view: a check that passes builds no string.)
void require_finite(std::string_view name, double v);
/// Require a finite value > 0.
void require_positive(std::string_view name, double v);
/// Require a finite value >= 0.
void require_non_negative(std::string_view name, double v);
/// Require a point that some structure may have: a finite coordinate or a non-empty name
/// (whether the structure has it is Structure::check_point's rule).
void require_point(std::string_view name, const Point& p);
/// Require a finite value in the closed interval [0, length].
void require_in_beam(std::string_view name, double x, double length);

/// The steps of a time grid t_k = k dt, k = 0 .. floor(t_end/dt + 1e-9): dt positive and
/// finite, t_end finite and >= dt, and at most kMaxSteps steps (docs/api.md).
int step_count(double dt, double t_end);

/// value formatted so that it reads differently from `limit` (more digits than %.6g when the
/// two would print alike): "1.0000004e+12" beside a limit of 1e12, not "1e+12".
std::string format_beyond(double value, double limit);

}  // namespace beamequip
