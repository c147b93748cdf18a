#pragma once
// The arguments of the hot methods (System.peak_response, System.peak_estimate), matched to
// their parameters without pybind11's per-parameter lookups.
//
// For a call with any keyword, pybind11 (3.1) looks every declared parameter up among the
// call's keywords by a str it interns from the parameter's C name, at every call: about 1k
// instructions a parameter, some 1 µs of a 14 µs call of peak_response(load,
// method="envelope") (docs/performance.md, the fifth round). A method bound as
// (self, *args, **kwargs) with a Parameters interns the names once, matches a keyword by
// pointer (by value where the caller's str is not the interned one), and refuses a call with
// the TypeError Python gives a function of that signature.
#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"

namespace bindings {

/// The parameters of a method after self: names, Python types (for the signature and the
/// messages), defaults.
class Parameters {
public:
    struct Parameter {
        const char* name;
        const char* type;           // as the signature shows it: "float", "str | None", ...
        py::object default_value;   // empty: required
    };

    /// `function`: the qualified name the messages use ("System.peak_response");
    /// `positional`: how many of `params`, from the first, may be given by position (the rest
    /// are keyword-only); `returns`: the return type the signature shows. Built once, at
    /// module initialization (the GIL held), and never destroyed (it holds Python objects,
    /// which must not be released after the interpreter has finalized).
    Parameters(std::string function, std::vector<Parameter> params, std::size_t positional,
               std::string returns)
        : m_function(std::move(function)),
          m_params(std::move(params)),
          m_positional(positional),
          m_returns(std::move(returns)) {
        for (const Parameter& p : m_params) {
            m_names.push_back(
                py::reinterpret_steal<py::object>(PyUnicode_InternFromString(p.name)));
        }
    }

    /// The call's arguments in parameter order, each default where not given (handles
    /// borrowed from the call's arguments and from this object's defaults, which outlive the
    /// call). N: the number of parameters.
    template <std::size_t N>
    std::array<py::handle, N> bind(const py::args& args, const py::kwargs& kwargs) const {
        std::array<py::handle, N> out{};
        if (N != m_params.size()) {
            throw std::logic_error(m_function + ": N is not the parameter count");
        }
        const std::size_t given = args.size();
        if (given > m_positional) {  // CPython's words, self counted
            std::size_t required = 0;
            while (required < m_positional && !m_params[required].default_value) ++required;
            throw py::type_error(m_function + "() takes from " + std::to_string(required + 1) +
                                 " to " + std::to_string(m_positional + 1) +
                                 " positional arguments but " + std::to_string(given + 1) +
                                 " were given");
        }
        for (std::size_t k = 0; k < given; ++k) out[k] = PyTuple_GET_ITEM(args.ptr(), k);
        PyObject *key = nullptr, *value = nullptr;
        Py_ssize_t pos = 0;
        while (kwargs && PyDict_Next(kwargs.ptr(), &pos, &key, &value)) {
            const std::size_t k = index_of(key);
            if (k == N) {
                throw py::type_error(m_function + "() got an unexpected keyword argument " +
                                     py::repr(key).cast<std::string>());
            }
            if (out[k]) {
                throw py::type_error(m_function + "() got multiple values for argument '" +
                                     m_params[k].name + "'");
            }
            out[k] = value;
        }
        for (std::size_t k = 0; k < N; ++k) {
            if (out[k]) continue;
            if (!m_params[k].default_value) {
                throw py::type_error(m_function + "() missing required argument: '" +
                                     m_params[k].name + "'");
            }
            out[k] = m_params[k].default_value;
        }
        return out;
    }

    /// Argument k of a bound call as T, by pybind11's conversion (the one a declared parameter
    /// gets); a value it refuses is a TypeError naming the parameter:
    /// "System.peak_response(): dt must be float, got str" (None for a class is a
    /// reference_cast_error, which is not a cast_error).
    template <class T, std::size_t N>
    T get(const std::array<py::handle, N>& a, std::size_t k) const {
        try {
            return py::cast<T>(a[k]);
        } catch (const py::cast_error&) {
            refuse(a[k], k);
        } catch (const py::reference_cast_error&) {
            refuse(a[k], k);
        }
    }

    /// "peak_response(self, load: ImpactLoad, method: str = 'newmark', ..., *, modes: str =
    /// 'perturbation', ...) -> numpy.ndarray": the first line of the docstring, as pybind11
    /// writes it for a declared signature.
    std::string signature() const {
        std::string s = m_function.substr(m_function.rfind('.') + 1) + "(self";
        for (std::size_t k = 0; k < m_params.size(); ++k) {
            const Parameter& p = m_params[k];
            if (k == m_positional) s += ", *";
            s += std::string(", ") + p.name + ": " + p.type;
            if (p.default_value) s += " = " + py::repr(p.default_value).cast<std::string>();
        }
        return s + ") -> " + m_returns;
    }

private:
    [[noreturn]] void refuse(py::handle value, std::size_t k) const {
        throw py::type_error(m_function + "(): " + m_params[k].name + " must be " +
                             m_params[k].type + ", got " +
                             std::string(py::str(py::type::of(value).attr("__name__"))));
    }
    // the parameter a keyword names; the parameter count if none
    std::size_t index_of(PyObject* key) const {
        for (std::size_t k = 0; k < m_names.size(); ++k) {
            if (m_names[k].ptr() == key) return k;
        }
        for (std::size_t k = 0; k < m_names.size(); ++k) {
            const int c = PyUnicode_Compare(key, m_names[k].ptr());
            if (c == 0) return k;
            if (c == -1 && PyErr_Occurred()) throw py::error_already_set();
        }
        return m_names.size();
    }

    std::string m_function;
    std::vector<Parameter> m_params;
    std::vector<py::object> m_names;  // the names, interned
    std::size_t m_positional;
    std::string m_returns;
};

}  // namespace bindings
