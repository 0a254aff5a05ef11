// Scene parameters declared and bound to their struct fields in one
// statement, as deal.II's ParameterAcceptor::add_parameter does: the name,
// the documentation and the pattern are written once, the default is the
// field's initial value, and the field receives every value the parameter
// handler is given (ParameterHandler::add_action).
#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace rockfill::cases
{
  /// The shortest text that reads back as the same double ("1e8", "0.5",
  /// "2.92e10"). deal.II's own conversion keeps 6 digits, which would turn
  /// a default such as 0.8074301822 into 0.80743.
  std::string
  default_text(double x);

  /// "1e5, 2e5, 3e5"
  std::string
  default_text(const std::vector<double> &x);

  /// The text of a field's value as a scene file would give it.
  template <class T>
  std::string
  parameter_text(const T &value)
  {
    if constexpr (std::is_same_v<T, bool>)
      return value ? "true" : "false";
    else if constexpr (std::is_floating_point_v<T>)
      return default_text(static_cast<double>(value));
    else if constexpr (std::is_integral_v<T>)
      return std::to_string(value);
    else if constexpr (std::is_same_v<T, std::vector<double>>)
      return default_text(value);
    else if constexpr (std::is_same_v<T, std::vector<std::string>>)
      {
        std::string s;
        for (const auto &v : value)
          s += (s.empty() ? "" : ", ") + v;
        return s;
      }
    else if constexpr (std::is_same_v<T, std::map<double, double>>)
      {
        std::string s;
        for (const auto &[k, v] : value)
          s +=
            (s.empty() ? "" : ", ") + default_text(k) + ":" + default_text(v);
        return s;
      }
    else
      return value; // std::string
  }

  /// A parameter's text that its pattern matched but that is no sound
  /// value: the message says why ("'inf' is not a finite number").
  class ParameterValueError : public std::invalid_argument
  {
  public:
    using std::invalid_argument::invalid_argument;
  };

  /// Throws ParameterValueError unless `text` is one finite decimal number
  /// (dem::parse_finite after trimming blanks): deal.II's patterns take
  /// "inf", "nan" or hex where a C library reads them.
  void
  check_number_text(const std::string &text);

  /// The same for each item of a comma-separated list.
  void
  check_list_text(const std::string &text);

  /// The same for each key and value of a "k:v, k:v" map, and no key twice
  /// (a map keeps one of two points silently).
  void
  check_map_text(const std::string &text);

  /// The checks of check_*_text() for a field of type T (none for text,
  /// flags and whole numbers, which deal.II's patterns read strictly).
  template <class T>
  void
  check_value_text(const std::string &text)
  {
    if constexpr (std::is_floating_point_v<T>)
      check_number_text(text);
    else if constexpr (std::is_same_v<T, std::vector<double>>)
      check_list_text(text);
    else if constexpr (std::is_same_v<T, std::map<double, double>>)
      check_map_text(text);
  }

  /**
   * @brief Declares `name` in the current subsection of `prm`, its default
   * the current value of `field`, and binds it: `field` takes every value
   * the handler is given (converted by deal.II's
   * Patterns::Tools::Convert). `field` must outlive `prm`.
   */
  template <class T>
  void
  bind_parameter(dealii::ParameterHandler            &prm,
                 const std::string                   &name,
                 T                                   &field,
                 const std::string                   &documentation,
                 const dealii::Patterns::PatternBase &pattern)
  {
    prm.declare_entry(name, parameter_text(field), pattern, documentation);
    std::shared_ptr<const dealii::Patterns::PatternBase> p = pattern.clone();
    prm.add_action(name, [&field, p](const std::string &value) {
      check_value_text<T>(value);
      field = dealii::Patterns::Tools::Convert<T>::to_value(value, *p);
    });
  }

  /// Binds one more field to an entry declared before (a parameter that
  /// several structs read, e.g. the friction of every contact law).
  template <class T>
  void
  also_bind_parameter(dealii::ParameterHandler            &prm,
                      const std::string                   &name,
                      T                                   &field,
                      const dealii::Patterns::PatternBase &pattern)
  {
    std::shared_ptr<const dealii::Patterns::PatternBase> p = pattern.clone();
    prm.add_action(name, [&field, p](const std::string &value) {
      check_value_text<T>(value);
      field = dealii::Patterns::Tools::Convert<T>::to_value(value, *p);
    });
  }
} // namespace rockfill::cases
