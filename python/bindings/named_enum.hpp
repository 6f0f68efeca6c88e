#pragma once
// Enums that Python may also name with a string (the API took strings before they were
// bound): bind_named_enum<E>() registers the enum and the strings that name each value, and
// a binding that declares its parameter as NamedEnum<E> accepts the enum or one of those
// strings ("inscribed", "hard", ...). An unknown string is a ValueError naming the parameter's
// kind, the string and the allowed names. pybind11 renders the parameter as `E | str`.
#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

namespace dexhand::python {

/// A parameter of enum type E that also accepts E's names (a thin wrapper: converts to E).
template <class E>
struct NamedEnum {
  E value{};
  NamedEnum() = default;
  NamedEnum(E v) : value(v) {}  // NOLINT: implicit, so defaults and arguments read as E
  operator E() const { return value; }
};

/// The strings that name E's values, and what an E is ("pyramid kind"), for the errors.
template <class E>
struct EnumNames {
  std::string python_name;  ///< "PyramidKind"
  std::string what;
  std::vector<std::pair<std::string, E>> names;
};

template <class E>
EnumNames<E>& enum_names() {
  static EnumNames<E> n;
  return n;
}

/// One value: its Python attribute name (upper case, like the other enums of the module)
/// and the strings that also name it (the first is the one the string API used).
template <class E>
struct NamedValue {
  const char* attribute;
  E value;
  std::vector<std::string> strings;
};

/// \brief Register E in \p scope as \p name with \p values; strings name them in NamedEnum<E>.
template <class E>
pybind11::enum_<E> bind_named_enum(pybind11::handle scope, const char* name, const char* what,
                                   const char* doc, const std::vector<NamedValue<E>>& values) {
  pybind11::enum_<E> e(scope, name, doc);
  EnumNames<E>& n = enum_names<E>();
  n.python_name = name;
  n.what = what;
  n.names.clear();
  for (const NamedValue<E>& v : values) {
    e.value(v.attribute, v.value);
    for (const std::string& s : v.strings) n.names.emplace_back(s, v.value);
  }
  // The API takes these strings as the enum, so `kind == "inscribed"` reads as if it
  // worked; pybind11's enum would say False. Comparing with a string is refused instead.
  auto refuse_str = [](const E& self, const pybind11::object& other, bool equal) -> pybind11::object {
    if (pybind11::isinstance<pybind11::str>(other)) {
      const EnumNames<E>& names = enum_names<E>();
      throw pybind11::type_error("comparing a " + names.python_name + " with the string '" +
                                 other.template cast<std::string>() + "' is never true: compare with " +
                                 names.python_name + "." + "<NAME> (" +
                                 pybind11::repr(pybind11::cast(self)).template cast<std::string>() +
                                 " is one), or with str(x).");
    }
    if (!pybind11::isinstance<E>(other)) return pybind11::reinterpret_borrow<pybind11::object>(Py_NotImplemented);
    return pybind11::bool_((self == other.cast<E>()) == equal);
  };
  // Replaced, not overloaded: def() would chain them after pybind11's own, which matches first.
  e.attr("__eq__") = pybind11::cpp_function(
      [refuse_str](const E& self, const pybind11::object& o) { return refuse_str(self, o, true); },
      pybind11::name("__eq__"), pybind11::is_method(e), pybind11::is_operator());
  e.attr("__ne__") = pybind11::cpp_function(
      [refuse_str](const E& self, const pybind11::object& o) { return refuse_str(self, o, false); },
      pybind11::name("__ne__"), pybind11::is_method(e), pybind11::is_operator());
  return e;
}

}  // namespace dexhand::python

namespace pybind11::detail {

template <class E>
struct type_caster<dexhand::python::NamedEnum<E>> {
  PYBIND11_TYPE_CASTER(dexhand::python::NamedEnum<E>, make_caster<E>::name + const_name(" | str"));

  bool load(handle src, bool convert) {
    if (isinstance<str>(src)) {
      const std::string s = src.cast<std::string>();
      const auto& n = dexhand::python::enum_names<E>();
      std::string allowed;
      for (const auto& [text, v] : n.names) {
        if (text == s) {
          value = dexhand::python::NamedEnum<E>(v);
          return true;
        }
        allowed += (allowed.empty() ? "'" : ", '") + text + "'";
      }
      throw value_error("unknown " + n.what + " '" + s + "' (allowed: " + allowed + ", or a " +
                        n.python_name + ")");
    }
    make_caster<E> inner;
    if (!inner.load(src, convert)) return false;
    value = dexhand::python::NamedEnum<E>(cast_op<E&>(inner));
    return true;
  }

  static handle cast(const dexhand::python::NamedEnum<E>& v, return_value_policy, handle parent) {
    return make_caster<E>::cast(v.value, return_value_policy::copy, parent);
  }
};

}  // namespace pybind11::detail
