#include "beamequip/validate.hpp"

#include <cmath>
#include <cstdio>

#include "beamequip/constants.hpp"

namespace beamequip {

namespace {
std::string format_precision(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    return buf;
}
}  // namespace

std::string format_value(double v) { return format_precision(v, 6); }

std::string format_beyond(double value, double limit) {
    std::string s = format_value(value);
    for (int digits = 7; digits <= 17 && s == format_value(limit); ++digits) {
        s = format_precision(value, digits);
        if (s != format_precision(limit, digits)) break;
    }
    return s;
}

std::string item_name(int r) { return "equipment[" + std::to_string(r) + "]"; }

InvalidArgument::InvalidArgument(std::string parameter, std::string requirement,
                                 std::string value, std::optional<double> number, int item)
    : std::invalid_argument(parameter + " must be " + requirement + ", got " + value),
      m_parameter(std::move(parameter)),
      m_requirement(std::move(requirement)),
      m_value(std::move(value)),
      m_number(number),
      m_item(item) {}

void fail(const std::string& name, const std::string& requirement, const std::string& value) {
    throw InvalidArgument(name, requirement, value);
}

void fail(const std::string& name, const std::string& requirement, double value) {
    throw InvalidArgument(name, requirement, format_value(value), value);
}

void fail_item(int item, const std::string& name, const std::string& requirement, double value) {
    throw InvalidArgument(name, requirement, format_value(value), value, item);
}

void fail_item(int item, const std::string& name, const std::string& requirement,
               const std::string& value) {
    throw InvalidArgument(name, requirement, value, std::nullopt, item);
}

void require_finite(std::string_view name, double v) {
    if (!std::isfinite(v)) fail(std::string(name), "finite", v);
}

void require_positive(std::string_view name, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) fail(std::string(name), "positive and finite", v);
}

int step_count(double dt, double t_end) {
    require_positive("dt", dt);
    require_finite("t_end", t_end);
    if (t_end < dt) fail("t_end", ">= dt (" + format_value(dt) + ")", t_end);
    const double steps = std::floor(t_end / dt + 1e-9);
    if (!(steps <= kMaxSteps)) {
        fail("t_end",
             "<= " + format_value(kMaxSteps * dt) + " (" + std::to_string(kMaxSteps) +
                 " steps of dt = " + format_value(dt) + ")",
             t_end);
    }
    return static_cast<int>(steps);
}

void require_non_negative(std::string_view name, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(std::string(name), "non-negative and finite", v);
}

void require_point(std::string_view name, const Point& p) {
    if (p.is_named()) {
        if (p.name().empty()) fail(std::string(name), "a non-empty point name", "''");
    } else {
        require_finite(name, p.coordinate());
    }
}

void require_in_beam(std::string_view name, double x, double length) {
    if (!std::isfinite(x) || x < 0.0 || x > length) {
        fail(std::string(name), "in [0, L] = [0, " + format_value(length) + "]", x);
    }
}

}  // namespace beamequip
