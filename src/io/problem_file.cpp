#include "primer/io/problem_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "primer/error.hpp"

namespace primer::io {

namespace {

// A plain YAML scalar as a JSON value: number, boolean, null or string.
json scalar_value(const YAML::Node& node) {
  const std::string& s = node.Scalar();
  if (node.Tag() == "!") return s;  // quoted: always a string
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  if (s == "~" || s == "null" || s.empty()) return nullptr;
  if (s == ".nan" || s == ".NaN" || s == ".NAN" || s == "nan" || s == "NaN")
    return std::numeric_limits<double>::quiet_NaN();
  if (s == ".inf" || s == "+.inf" || s == "inf" || s == ".Inf") return std::numeric_limits<double>::infinity();
  if (s == "-.inf" || s == "-inf" || s == "-.Inf") return -std::numeric_limits<double>::infinity();
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  return s;
}

json to_json(const YAML::Node& node, std::string_view where) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: return nullptr;
    case YAML::NodeType::Scalar: return scalar_value(node);
    case YAML::NodeType::Sequence: {
      json out = json::array();
      for (const auto& item : node) out.push_back(to_json(item, where));
      return out;
    }
    case YAML::NodeType::Map: {
      json out = json::object();
      for (const auto& kv : node) {
        const std::string key = kv.first.as<std::string>();
        if (out.contains(key))
          throw input_error(key, std::string(where) + ": key '" + key + "' is given twice");
        out[key] = to_json(kv.second, where);
      }
      return out;
    }
  }
  return nullptr;
}

std::string describe(const json& v) {
  if (v.is_number()) return format_number(v.get<double>());
  if (v.is_string()) {
    std::string out(1, '\'');  // built up in place: GCC 12 misreports "'" + s as -Wrestrict
    out.append(v.get<std::string>()).push_back('\'');
    return out;
  }
  return v.dump();
}

}  // namespace

json parse_yaml(std::string_view text, std::string_view where) {
  try {
    return to_json(YAML::Load(std::string(text)), where);
  } catch (const YAML::Exception& e) {
    std::ostringstream os;
    os << where << ": malformed YAML at line " << e.mark.line + 1 << ", column " << e.mark.column + 1
       << ": " << e.msg;
    throw input_error("file", os.str());
  }
}

json load_problem_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw input_error("file", "cannot read problem file '" + path.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  json doc = parse_yaml(ss.str(), path.string());
  if (!doc.is_object())
    throw input_error("file", path.string() + ": a problem file must be a YAML mapping of keys");
  return doc;
}

void apply_override(json& doc, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw input_error("--set", "--set expects KEY=VALUE, got '" + std::string(assignment) + "'");
  const std::string key(assignment.substr(0, eq));
  const json value = parse_yaml(assignment.substr(eq + 1), "--set " + key);
  json* node = &doc;
  std::string::size_type start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (dot == std::string::npos) {
      (*node)[part] = value;
      return;
    }
    json& child = (*node)[part];
    if (child.is_null()) child = json::object();
    if (!child.is_object())
      throw input_error(key, "--set " + key + ": '" + key.substr(0, dot) + "' is not a mapping");
    node = &child;
    start = dot + 1;
  }
}

key_reader::key_reader(const json& doc, std::string context, std::string prefix)
    : m_doc(doc), m_context(std::move(context)), m_prefix(std::move(prefix)) {}

std::string key_reader::name(const std::string& key) const {
  return m_prefix.empty() ? key : m_prefix + "." + key;
}

bool key_reader::has(const std::string& key) const { return m_doc.contains(key) && !m_doc.at(key).is_null(); }

void key_reader::ignore(const std::string& key) { m_read.insert(key); }

std::string key_reader::choice(const std::string& key, const std::vector<std::string>& allowed,
                               std::optional<std::string> fallback) {
  m_read.insert(key);
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  if (!has(key)) {
    if (fallback) return *fallback;
    throw_input_error(m_context, name(key), "given (one of " + list + ")", "nothing");
  }
  const json& v = m_doc.at(key);
  if (v.is_string())
    for (const auto& a : allowed)
      if (v.get<std::string>() == a) return a;
  throw_input_error(m_context, name(key), "one of " + list, describe(v));
}

bool key_reader::flag(const std::string& key, bool fallback) {
  m_read.insert(key);
  if (!has(key)) return fallback;
  const json& v = m_doc.at(key);
  if (!v.is_boolean()) throw_input_error(m_context, name(key), "true or false", describe(v));
  return v.get<bool>();
}

double key_reader::number(const std::string& key, double lo, double hi, std::optional<double> fallback) {
  m_read.insert(key);
  if (!has(key)) {
    if (fallback) return *fallback;
    throw_input_error(m_context, name(key), "given (a number)", "nothing");
  }
  const json& v = m_doc.at(key);
  if (!v.is_number()) throw_input_error(m_context, name(key), "a number", describe(v));
  const double x = v.get<double>();
  require_in_range(m_context, name(key), x, lo, hi);
  return x;
}

std::vector<double> key_reader::vector(const std::string& key, std::size_t size, double lo, double hi) {
  m_read.insert(key);
  const std::string want = "a list of " + std::to_string(size) + " numbers";
  if (!has(key)) throw_input_error(m_context, name(key), "given (" + want + ")", "nothing");
  const json& v = m_doc.at(key);
  if (!v.is_array() || v.size() != size) throw_input_error(m_context, name(key), want, describe(v));
  std::vector<double> out;
  for (std::size_t i = 0; i < size; ++i) {
    const std::string item = name(key) + "[" + std::to_string(i) + "]";
    if (!v[i].is_number()) throw_input_error(m_context, item, "a number", describe(v[i]));
    out.push_back(v[i].get<double>());
    require_in_range(m_context, item, out.back(), lo, hi);
  }
  return out;
}

void key_reader::finish(const std::vector<std::string>& accepted) const {
  for (const auto& [key, value] : m_doc.items()) {
    if (m_read.count(key)) continue;
    std::string list;
    for (const auto& a : accepted) list += (list.empty() ? "" : ", ") + a;
    throw input_error(name(key), m_context + ": unknown key '" + name(key) + "' (accepted keys: " + list + ")");
  }
}

}  // namespace primer::io
