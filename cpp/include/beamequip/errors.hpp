#pragma once
/// \file errors.hpp
/// The exceptions of the core and the one way numbers are written into their messages.
///
/// A bad input throws InvalidArgument, whose message is "<parameter> must be <requirement>, got
/// <value>" and which carries those three parts (and the item index, when the parameter belongs
/// to one equipment item) so that a caller can report them in its own terms without parsing the
/// text. It derives from std::invalid_argument: code that catches that keeps working. The Python
/// bindings turn it into beamequip.InvalidArgumentError (a ValueError) with the same attributes.

#include <optional>
#include <stdexcept>
#include <string>

namespace beamequip {

/// Format a number the way every message of the project does (%.6g).
std::string format_value(double v);

/// The name of equipment item r (0-based) in every message of the core: "equipment[r]".
std::string item_name(int r);

/// A bad input: one parameter, what it must be, and what it was.
class InvalidArgument : public std::invalid_argument {
public:
    /// \param parameter    the parameter's name as the caller spells it ("EI", "equipment[0].x")
    /// \param requirement  what it must be ("positive and finite")
    /// \param value        the bad value as shown in the message ("-1", "'foo'", "an empty list")
    /// \param number       the bad value as a number, when it is one
    /// \param item         the equipment index the parameter belongs to, or -1
    InvalidArgument(std::string parameter, std::string requirement, std::string value,
                    std::optional<double> number = std::nullopt, int item = -1);

    const std::string& parameter() const { return m_parameter; }
    const std::string& requirement() const { return m_requirement; }
    /// The bad value as the message shows it.
    const std::string& value() const { return m_value; }
    /// The bad value as a number (empty when it is not one, e.g. an unknown method name).
    const std::optional<double>& number() const { return m_number; }
    /// The equipment index (0-based) the parameter belongs to, -1 if none.
    int item() const { return m_item; }

private:
    std::string m_parameter, m_requirement, m_value;
    std::optional<double> m_number;
    int m_item;
};

}  // namespace beamequip
