// SPDX-License-Identifier: MIT
#include "slam2d/config/pipeline_config_yaml.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <type_traits>

#include "slam2d/config/enum_names.h"
#include "slam2d/config/pipeline_parameters.h"
#include "slam2d/core/error.h"

namespace slam2d {
namespace {

std::size_t LineOf(const YAML::Node& node) {
  return static_cast<std::size_t>(node.Mark().line + 1);
}

/// Levenshtein distance, for "did you mean".
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// " (did you mean 'x'?)" for the nearest of `names` when it is close, else a pointer to the list.
std::string Suggestion(std::string_view wrong, const std::vector<std::string_view>& names) {
  std::string_view best;
  std::size_t best_distance = 4;  // farther than 3 edits is no suggestion
  for (std::string_view n : names) {
    const std::size_t d = EditDistance(wrong, n);
    if (d < best_distance) {
      best = n;
      best_distance = d;
    }
  }
  if (best.empty()) return " (slam2d run --print-config lists them)";
  return " (did you mean '" + std::string(best) + "'?)";
}

/// Sets the member of `ref` from a scalar node, checking its type and the row's bounds; throws
/// Error saying what is wrong (the caller adds the file, line and name).
void Assign(const Parameter& row, const ParameterRef& ref, const YAML::Node& node) {
  const std::string text = node.Scalar();
  auto number = [&]() {
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      throw Error("'" + text + "' is not a number");
    }
    if (!std::isfinite(v) || v < row.min || v > row.max) {
      throw Error(text + " outside " + ParameterRange(row));
    }
    return v;
  };
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, bool>) {
          try {
            *p = node.as<bool>();
          } catch (const YAML::Exception&) {
            throw Error("'" + text + "' is not true or false");
          }
        } else if constexpr (std::is_same_v<T, std::string>) {
          *p = text;
        } else if constexpr (std::is_same_v<T, RobustKernel>) {
          *p = ParseRobustKernel(text);
        } else if constexpr (std::is_same_v<T, FactorMethod>) {
          *p = ParseFactorMethod(text);
        } else if constexpr (std::is_same_v<T, FillOrdering>) {
          *p = ParseFillOrdering(text);
        } else if constexpr (std::is_enum_v<T>) {
          *p = ParseEnum<T>(text);
        } else if constexpr (std::is_same_v<T, double>) {
          *p = number();
        } else {
          const double v = number();
          if (v != std::floor(v)) throw Error("'" + text + "' is not an integer");
          *p = static_cast<T>(v);
        }
      },
      ref);
}

YAML::Node Load(const std::string& path) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ParseError(path, 0, "cannot open config file");
  } catch (const YAML::Exception& e) {
    throw ParseError(path, static_cast<std::size_t>(e.mark.line + 1),
                     "YAML syntax error: " + e.msg);
  }
}

/// Reads one section's keys into `config`; `first_line` remembers where each was given.
void ReadSection(const std::string& path, const std::string& section, const YAML::Node& keys,
                 PipelineConfig& config, std::map<std::string, std::size_t>& first_line) {
  const auto rows = PipelineParameters();
  for (const auto& kv : keys) {
    const std::size_t line = LineOf(kv.first);
    if (!kv.first.IsScalar()) throw ParseError(path, line, section + ": key must be a plain word");
    const std::string key = kv.first.Scalar();
    const std::string name = section + "." + key;
    const auto row = std::find_if(rows.begin(), rows.end(), [&](const Parameter& p) {
      return p.section == section && p.key == key;
    });
    if (row == rows.end()) {
      std::vector<std::string_view> names;
      for (const Parameter& p : rows) {
        if (p.section == section) names.push_back(p.key);
      }
      throw ParseError(path, line, name + ": unknown key" + Suggestion(key, names));
    }
    const auto [seen, fresh] = first_line.emplace(name, line);
    if (!fresh) {
      throw ParseError(path, line,
                       name + ": given twice (first on line " + std::to_string(seen->second) + ")");
    }
    if (!kv.second.IsScalar()) throw ParseError(path, line, name + ": expected a single value");
    try {
      Assign(*row, row->field(config), kv.second);
    } catch (const Error& e) {
      throw ParseError(path, LineOf(kv.second), name + ": " + e.what());
    }
  }
}

/// `text` as comment lines of at most 100 columns, each starting with `indent` "# ".
void WriteComment(std::ostream& os, const std::string& indent, const std::string& text) {
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    if (!line.empty() && indent.size() + 2 + line.size() + 1 + word.size() > 100) {
      os << indent << "# " << line << "\n";
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
  }
  if (!line.empty()) os << indent << "# " << line << "\n";
}

std::string Capitalised(std::string_view s) {
  std::string out(s);
  if (!out.empty() && out[0] >= 'a' && out[0] <= 'z')
    out[0] = static_cast<char>(out[0] - 'a' + 'A');
  return out;
}

/// The meaning as a sentence.
std::string Sentence(std::string_view meaning) {
  std::string text = Capitalised(meaning);
  if (!text.empty() && text.back() != '.') text += '.';
  return text;
}

/// "[unit] Meaning." as a comment says it.
std::string Describe(const Parameter& p) {
  std::string text;
  if (!p.unit.empty()) {
    text += '[';
    text += p.unit;
    text += "] ";
  }
  text += Sentence(p.meaning);
  return text;
}

std::string TableCell(std::string text) {
  for (std::size_t at = text.find('|'); at != std::string::npos; at = text.find('|', at + 2)) {
    text.replace(at, 1, "\\|");
  }
  return text;
}

}  // namespace

PipelineConfig ReadPipelineConfig(const std::string& path) {
  PipelineConfig config;
  const YAML::Node root = Load(path);
  if (root.IsNull()) return config;  // an empty file keeps every default
  if (!root.IsMap()) throw ParseError(path, 1, "config must be a map of sections");
  std::vector<std::string_view> sections;
  for (const ParameterSection& s : PipelineParameterSections()) sections.push_back(s.name);
  std::map<std::string, std::size_t> first_line;
  std::map<std::string, std::size_t> section_line;
  for (const auto& section : root) {
    const std::size_t line = LineOf(section.first);
    if (!section.first.IsScalar())
      throw ParseError(path, line, "section name must be a plain word");
    const std::string s = section.first.Scalar();
    if (std::find(sections.begin(), sections.end(), s) == sections.end()) {
      throw ParseError(path, line, s + ": unknown section" + Suggestion(s, sections));
    }
    const auto [seen, fresh] = section_line.emplace(s, line);
    if (!fresh) {
      throw ParseError(
          path, line,
          s + ": section given twice (first on line " + std::to_string(seen->second) + ")");
    }
    if (section.second.IsNull()) continue;  // a section with every key commented out
    if (!section.second.IsMap())
      throw ParseError(path, line, s + ": section must be a map of keys");
    ReadSection(path, s, section.second, config, first_line);
  }
  return config;
}

void PrintPipelineConfig(std::ostream& os, const PipelineConfig& config) {
  PipelineConfig copy = config;
  os << "# slam2d run configuration: every parameter with its value.\n"
     << "# Pass a file with any subset of these to `slam2d run --config FILE.yaml`.\n";
  for (const ParameterSection& section : PipelineParameterSections()) {
    os << "\n";
    WriteComment(os, "", std::string(section.meaning));
    os << section.name << ":\n";
    for (const Parameter& p : PipelineParameters()) {
      if (p.section != section.name) continue;
      WriteComment(os, "  ", Describe(p));
      os << "  " << p.key << ": " << FormatParameter(p.field(copy)) << "\n";
    }
  }
}

void PrintParameterReference(std::ostream& os) {
  PipelineConfig defaults;
  os << "# slam2d run parameters\n\n"
     << "Generated by `slam2d run --print-config --markdown` from the parameter table in\n"
     << "`config/src/` (pipeline_parameters.cpp, loop_parameters.cpp, parameter_rows.h); do not\n"
     << "edit by hand. A YAML file passed to `slam2d run --config FILE.yaml` sets any subset of\n"
     << "them (`section:`, then `  key: value` lines); `slam2d run --print-config` prints them\n"
     << "all with their values. A unit `m, rad` applies to a step's position and heading alike.\n";
  for (const ParameterSection& section : PipelineParameterSections()) {
    os << "\n## " << section.name << "\n\n"
       << section.meaning << "\n\n"
       << "| parameter | default | unit | range | meaning |\n|---|---|---|---|---|\n";
    for (const Parameter& p : PipelineParameters()) {
      if (p.section != section.name) continue;
      os << "| `" << p.key << "` | " << TableCell(FormatParameter(p.field(defaults))) << " | "
         << p.unit << " | " << TableCell(ParameterRange(p)) << " | "
         << TableCell(Sentence(p.meaning)) << " |\n";
    }
  }
}

}  // namespace slam2d
