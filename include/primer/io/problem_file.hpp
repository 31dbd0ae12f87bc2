#pragma once
// Problem files: YAML read into a JSON tree, command-line overrides, and validated key access.
//
// A problem file is a YAML mapping whose `problem:` key names the family; every other key is the
// family's. Scalars become JSON numbers (including .nan / .inf, so that validation can reject
// them by name), booleans or strings (a quoted scalar always stays a string).
//
// Overrides `KEY=VALUE` replace or add a key; VALUE is YAML flow syntax, so vectors are written
// [a,b,c]; a dotted KEY (a.b) addresses a nested mapping.
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace primer::io {

using json = nlohmann::ordered_json;

// Parses YAML text; `where` names the source in error messages (input_error on malformed text).
json parse_yaml(std::string_view text, std::string_view where);

// Reads and parses a problem file (input_error when unreadable or malformed).
json load_problem_file(const std::filesystem::path& path);

// Applies one KEY=VALUE override to the document.
void apply_override(json& doc, std::string_view assignment);

// Reads the keys of one mapping with validation; every key of the mapping must be read (or
// declared with `ignore`) before finish(), which rejects the rest by name.
class key_reader {
 public:
  // `context` prefixes messages ("attitude"); `prefix` is the dotted path of a nested mapping.
  key_reader(const json& doc, std::string context, std::string prefix = "");

  [[nodiscard]] bool has(const std::string& key) const;
  // One of `allowed`; `fallback` when absent (absent without fallback is an error).
  std::string choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::optional<std::string> fallback = std::nullopt);
  // true or false; `fallback` when absent.
  bool flag(const std::string& key, bool fallback);
  // A finite number in [lo, hi].
  double number(const std::string& key, double lo, double hi,
                std::optional<double> fallback = std::nullopt);
  // A list of exactly `size` finite numbers, each in [lo, hi].
  std::vector<double> vector(const std::string& key, std::size_t size, double lo, double hi);
  // Marks a key as known without reading it.
  void ignore(const std::string& key);
  // Rejects every key not read, listing the keys this family accepts.
  void finish(const std::vector<std::string>& accepted) const;

 private:
  [[nodiscard]] std::string name(const std::string& key) const;
  const json& m_doc;
  std::string m_context;
  std::string m_prefix;
  std::set<std::string> m_read;
};

}  // namespace primer::io
