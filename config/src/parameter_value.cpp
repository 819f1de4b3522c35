// SPDX-License-Identifier: MIT
// How a parameter's value is spelled and what it may be.
#include <charconv>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "slam2d/config/enum_names.h"
#include "slam2d/config/pipeline_parameters.h"

namespace slam2d {
namespace {

/// The shortest text that reads back as `v`: fixed-point from 1e-4 to 1e7, else scientific
/// with a decimal point in the mantissa ("1.0e-05", which YAML 1.1 readers also take as a number).
std::string FormatNumber(double v) {
  char buffer[400];
  const double magnitude = std::abs(v);
  const bool fixed = magnitude == 0.0 || (magnitude >= 1e-4 && magnitude < 1e7);
  const auto [end, ec] =
      std::to_chars(buffer, buffer + sizeof buffer, v,
                    fixed ? std::chars_format::fixed : std::chars_format::scientific);
  if (ec != std::errc()) return "nan";
  std::string text(buffer, end);
  const std::size_t e = text.find('e');
  if (e != std::string::npos && text.find('.') == std::string::npos) text.insert(e, ".0");
  return text;
}

template <typename E>
std::string EnumChoices() {
  std::vector<std::string_view> names;
  for (const EnumName<E>& n : EnumNames(E{})) names.push_back(n.name);
  return JoinChoices(names, " or ");
}

/// The choices of a back-end enum, as its ToString spells them.
template <typename E, std::size_t N>
std::string ToStringChoices(const E (&values)[N]) {
  std::vector<std::string_view> names;
  for (E v : values) names.push_back(ToString(v));
  return JoinChoices(names, " or ");
}

/// The kernels' names as ToString spells them, without their parameter.
std::string KernelChoices() {
  std::vector<std::string> names;
  for (RobustKernelType t : {RobustKernelType::kNone, RobustKernelType::kHuber,
                             RobustKernelType::kCauchy, RobustKernelType::kDcs}) {
    const std::string name = ToString(RobustKernel{t, 1.0});
    names.push_back(name.substr(0, name.find(':')));
  }
  const std::vector<std::string_view> views(names.begin(), names.end());
  return JoinChoices(views, " or ") + ", optionally :param > 0";
}

/// A YAML double-quoted string ("" for an empty one).
std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + '"';
}

}  // namespace

std::string Parameter::name() const {
  std::string out(section);
  out += '.';
  out += key;
  return out;
}

std::string FormatParameter(const ParameterRef& ref) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          return *p ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return Quoted(*p);
        } else if constexpr (std::is_same_v<T, double>) {
          return FormatNumber(*p);
        } else if constexpr (std::is_integral_v<T>) {
          return std::to_string(*p);
        } else if constexpr (std::is_same_v<T, RobustKernel> || std::is_same_v<T, FactorMethod> ||
                             std::is_same_v<T, FillOrdering>) {
          return ToString(*p);
        } else {
          return std::string(NameOf(*p));
        }
      },
      ref);
}

std::string ParameterRange(const Parameter& parameter) {
  PipelineConfig probe;  // only the member's type is looked at
  return std::visit(
      [&](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          return "true or false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return "a name, \"\" = automatic";
        } else if constexpr (std::is_same_v<T, double> || std::is_integral_v<T>) {
          std::string range = "[";
          range += FormatNumber(parameter.min);
          range += ", ";
          range += FormatNumber(parameter.max);
          range += ']';
          return range;
        } else if constexpr (std::is_same_v<T, RobustKernel>) {
          return KernelChoices();
        } else if constexpr (std::is_same_v<T, FactorMethod>) {
          return ToStringChoices(kFactorMethods);
        } else if constexpr (std::is_same_v<T, FillOrdering>) {
          return ToStringChoices(kFillOrderings);
        } else {
          return EnumChoices<T>();
        }
      },
      parameter.field(probe));
}

}  // namespace slam2d
