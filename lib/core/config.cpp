#include "core/config.hpp"

#include <yaml-cpp/eventhandler.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <system_error>

#include "core/foreign_names.hpp"
#include "core/text.hpp"

namespace marl {

namespace fs = std::filesystem;

namespace {

SourceLocation at_mark(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null()) return {file, 0, 0};
  return {file, mark.line + 1, mark.column + 1};
}

std::string describe_node(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      return "nothing (an empty value)";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Scalar:
      return "'" + printable(node.Scalar()) + "'";
  }
  return "an unknown node";
}

std::optional<std::int64_t> parse_integer(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc() && ptr == text.data() + text.size() && !text.empty()) return value;
  // Accept integral values written in scientific notation ("1e6" steps).
  double d = 0;
  const auto [dptr, dec] = std::from_chars(text.data(), text.data() + text.size(), d);
  if (dec == std::errc() && dptr == text.data() + text.size() && std::isfinite(d) &&
      d == std::floor(d) && std::fabs(d) < 9.0e15) {
    return static_cast<std::int64_t>(d);
  }
  return std::nullopt;
}

// Digits with an optional sign: an integer, however long.
bool is_integer_literal(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  if (text.empty()) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

// YAML's spellings of infinity and NaN (.inf, -.Inf, .NaN, ...), which from_chars does not read.
bool is_yaml_non_finite(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  for (const char* spelling : {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF"}) {
    if (text == spelling) return true;
  }
  return false;
}

std::optional<double> parse_real(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) return std::nullopt;
  return value;
}

std::optional<bool> parse_bool(std::string_view text) {
  std::string lower(text);
  for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "true") return true;
  if (lower == "false") return false;
  return std::nullopt;
}

bool in_range(const ParamSpec& spec, double v) {
  if (spec.min && (spec.min_exclusive ? !(v > *spec.min) : !(v >= *spec.min))) return false;
  if (spec.max && (spec.max_exclusive ? !(v < *spec.max) : !(v <= *spec.max))) return false;
  return true;
}

// Sees a document's events, to count documents without YAML::LoadAll: in yaml-cpp 0.7 LoadAll
// loops forever (allocating) on a stray flow indicator such as a ',' at the top level (fixed
// upstream in yaml-cpp PR 1319; found here by fuzzing). There the parser reports, again and
// again, a document that is one null node at the same place.
class DocumentEvents final : public YAML::EventHandler {
 public:
  bool only_null() const { return nodes_ == 1 && null_; }
  const YAML::Mark& mark() const { return mark_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    if (nodes_++ == 0) mark_ = mark;
    null_ = true;
  }
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { ++nodes_; }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {
    ++nodes_;
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    ++nodes_;
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    ++nodes_;
  }
  void OnMapEnd() override {}

 private:
  int nodes_ = 0;
  bool null_ = false;
  YAML::Mark mark_ = YAML::Mark::null_mark();
};

int count_documents(std::string_view text, const std::string& display_name) {
  std::istringstream in{std::string(text)};
  YAML::Parser parser(in);
  int count = 0;
  std::optional<YAML::Mark> last_null;
  for (DocumentEvents events; parser.HandleNextDocument(events); events = DocumentEvents()) {
    if (events.only_null()) {
      const YAML::Mark& m = events.mark();
      if (last_null && last_null->pos == m.pos) {
        const auto at = static_cast<std::size_t>(m.pos);
        const std::string what =
            at < text.size() ? "'" + printable(text.substr(at, 1)) + "'" : std::string("the end");
        throw InputError(at_mark(display_name, m), "", "malformed YAML: unexpected " + what);
      }
      last_null = m;
    }
    ++count;
  }
  return count;
}

}  // namespace

ConfigDocument::ConfigDocument(YAML::Node root, std::string display_name, fs::path base_dir)
    : root_(std::move(root)),
      display_name_(std::move(display_name)),
      base_dir_(std::move(base_dir)) {}

ConfigDocument ConfigDocument::from_string(std::string_view text, std::string display_name,
                                           fs::path base_dir) {
  // YAML allows no C0 control character but tab and line breaks (YAML 1.2, 5.1), and yaml-cpp
  // can loop forever on some (found by fuzzing: a NUL after a flow indicator).
  int line = 1, column = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", c);
      throw InputError({display_name, line, column}, "",
                       std::string("control character ") + code +
                           " in the config; YAML allows only tab, line feed and carriage return");
    }
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  std::vector<YAML::Node> documents;
  try {
    const int count = count_documents(text, display_name);
    if (count > 1) {
      throw InputError({display_name, 0, 0}, "",
                       "expected one YAML document, found " + std::to_string(count));
    }
    if (count == 1) documents.push_back(YAML::Load(std::string(text)));
  } catch (const YAML::Exception& e) {
    throw InputError(at_mark(display_name, e.mark), "", "malformed YAML: " + e.msg);
  }
  if (documents.empty() || documents[0].IsNull()) {
    throw InputError({display_name, 0, 0}, "", "the config is empty");
  }
  if (!documents[0].IsMap()) {
    throw InputError(at_mark(display_name, documents[0].Mark()), "",
                     "the top level of a config must be a mapping of sections, found " +
                         describe_node(documents[0]));
  }
  return ConfigDocument(documents[0], std::move(display_name), std::move(base_dir));
}

ConfigDocument ConfigDocument::from_file(const fs::path& path) {
  std::error_code ec;
  const std::string shown = printable(path.string());
  if (fs::is_directory(path, ec)) {
    throw InputError({shown, 0, 0}, "", "is a directory, expected a YAML config file");
  }
  const fs::file_status status = fs::status(path, ec);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    // A FIFO would block and /dev/zero never ends: configs are files.
    throw InputError({shown, 0, 0}, "", "is not a regular file, expected a YAML config file");
  }
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxConfigBytes) {
      throw InputError({shown, 0, 0}, "",
                       "is " + std::to_string(size) + " bytes, more than a config may be (" +
                           std::to_string(kMaxConfigBytes) + ")");
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({shown, 0, 0}, "",
                     "cannot read config file: " + std::generic_category().message(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  fs::path base = fs::absolute(path, ec).parent_path();
  return from_string(text.str(), path.string(), base);
}

void ConfigDocument::apply_override(std::string_view assignment, std::string_view source) {
  const std::string origin = std::string(source) + " '" + printable(assignment) + "'";
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos) {
    throw InputError({origin, 0, 0}, "", "an override must look like key.path=value");
  }
  const std::string path(assignment.substr(0, eq));
  const std::vector<std::string> keys = split(path, '.');
  for (const auto& key : keys) {
    if (key.empty()) {
      throw InputError({origin, 0, 0}, path, "empty key in the key path");
    }
  }
  YAML::Node value;
  try {
    value = YAML::Load(std::string(assignment.substr(eq + 1)));
  } catch (const YAML::Exception& e) {
    throw InputError({origin, 0, 0}, path, "malformed YAML value: " + e.msg);
  }
  YAML::Node current = root_;
  std::string walked;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    walked += (i ? "." : "") + keys[i];
    YAML::Node next = current[keys[i]];
    if (!next.IsDefined() || next.IsNull()) {
      current[keys[i]] = YAML::Node(YAML::NodeType::Map);
      next = current[keys[i]];
    } else if (!next.IsMap()) {
      throw InputError({origin, 0, 0}, path,
                       "cannot set a key inside '" + walked + "', which is " + describe_node(next));
    }
    current.reset(next);
  }
  current[keys.back()] = value;
  overrides_[path] = origin;
}

const std::string* ConfigDocument::override_for(std::string_view path) const {
  // The override that set this node or the nearest parent of it.
  std::string_view p = path;
  while (true) {
    auto it = overrides_.find(p);
    if (it != overrides_.end()) return &it->second;
    // Parents of "a.b[2].c" are "a.b[2]", "a.b" and "a".
    const std::size_t dot = p.rfind('.'), bracket = p.rfind('[');
    const std::size_t cut = dot == std::string_view::npos       ? bracket
                            : bracket == std::string_view::npos ? dot
                                                                : std::max(dot, bracket);
    if (cut == std::string_view::npos || cut == 0) return nullptr;
    p = p.substr(0, cut);
  }
}

SourceLocation ConfigDocument::location(const YAML::Node& node, std::string_view path) const {
  if (const std::string* origin = override_for(path)) return {*origin, 0, 0};
  if (!node.IsDefined() || node.Mark().is_null()) {
    // A mapping that only an override of one of its keys created.
    const std::string prefix = std::string(path) + ".";
    for (const auto& [key, origin] : overrides_) {
      if (key.starts_with(prefix)) return {origin, 0, 0};
    }
    return {display_name_, 0, 0};
  }
  return at_mark(display_name_, node.Mark());
}

std::vector<std::pair<std::string, YAML::Node>> ConfigDocument::mapping_entries(
    const YAML::Node& node, const std::string& path) const {
  std::vector<std::pair<std::string, YAML::Node>> entries;
  if (!node.IsDefined() || node.IsNull()) return entries;
  if (!node.IsMap()) {
    throw InputError(location(node, path), path,
                     "expected a mapping, found " + describe_node(node));
  }
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string child_path = path.empty() ? "" : path + ".";
    if (!kv.first.IsScalar()) {
      throw InputError(location(kv.first, path), path, "keys must be plain names");
    }
    const std::string key = kv.first.Scalar();
    if (!seen.insert(key).second) {
      // Written twice in the file: an override of the same key does not make it the culprit.
      const SourceLocation where = kv.first.Mark().is_null()
                                       ? location(kv.first, child_path + key)
                                       : at_mark(display_name_, kv.first.Mark());
      throw InputError(where, child_path + key, "duplicate key (each key may appear once)");
    }
    entries.emplace_back(key, kv.second);
  }
  return entries;
}

Value ConfigDocument::parse_value(const YAML::Node& node, const std::string& path,
                                  const ParamSpec& spec) const {
  const SourceLocation where = location(node, path);
  auto wrong = [&](const std::string& found) -> InputError {
    return InputError(where, path, "expected " + spec.expectation() + ", found " + found);
  };
  if (!node.IsScalar()) throw wrong(describe_node(node));
  const std::string& text = node.Scalar();
  switch (spec.kind) {
    case ParamKind::Bool: {
      auto b = parse_bool(text);
      if (!b) throw wrong(describe_node(node));
      return *b;
    }
    case ParamKind::Int: {
      auto i = parse_integer(text);
      if (!i && is_integer_literal(text)) {
        throw InputError(
            where, path,
            printable(text) + " is too large for a 64-bit integer; expected " + spec.expectation());
      }
      if (!i) throw wrong(describe_node(node));
      if (!in_range(spec, static_cast<double>(*i))) {
        throw InputError(where, path,
                         printable(text) + " is out of range; expected " + spec.expectation());
      }
      return *i;
    }
    case ParamKind::Real: {
      auto r = parse_real(text);
      if (!r && is_yaml_non_finite(text)) r = std::numeric_limits<double>::quiet_NaN();
      if (!r) throw wrong(describe_node(node));
      if (!std::isfinite(*r)) throw wrong("the non-finite value " + describe_node(node));
      if (!in_range(spec, *r)) {
        throw InputError(where, path,
                         printable(text) + " is out of range; expected " + spec.expectation());
      }
      return *r;
    }
    case ParamKind::String:
      return text;
    case ParamKind::Choice: {
      for (const auto& c : spec.choices) {
        if (c == text) return text;
      }
      std::string message = "expected " + spec.expectation() + ", found '" + printable(text) + "'";
      const std::string guess = closest_match(text, spec.choices);
      if (!guess.empty()) message += "; did you mean '" + guess + "'?";
      throw InputError(where, path, message);
    }
    case ParamKind::InputFile: {
      if (text.empty()) throw wrong("an empty path");
      // Paths written in a file are relative to that file's folder; paths given on the command
      // line are relative to the working directory.
      const fs::path base = override_for(path) ? fs::current_path() : base_dir_;
      const fs::path p = fs::path(text).is_absolute() ? fs::path(text) : base / text;
      std::error_code ec;
      if (!fs::exists(p, ec)) {
        // A resolved config names the copies its run folder keeps (ExperimentSpec::input_files).
        const std::string hint =
            text.starts_with("inputs/")
                ? "; a run's config.resolved.yaml names the copies in its run folder's inputs/"
                : "";
        throw InputError(where, path,
                         "file '" + printable(text) + "' does not exist (looked for " +
                             printable(p.lexically_normal().string()) + ")" + hint);
      }
      if (!fs::is_regular_file(p, ec)) {
        throw InputError(where, path, "'" + printable(text) + "' is not a regular file");
      }
      return fs::absolute(p, ec).lexically_normal().string();
    }
  }
  throw wrong(describe_node(node));
}

Params ConfigDocument::validate_section(const YAML::Node& node, const std::string& path,
                                        const Schema& schema,
                                        std::span<const std::string> reserved) const {
  Params params(path, location(node, path));
  for (const auto& [key, value] : mapping_entries(node, path)) {
    const std::string key_path = path + "." + key;
    bool is_reserved = false;
    for (const auto& r : reserved) is_reserved = is_reserved || r == key;
    if (is_reserved) continue;
    const ParamSpec* spec = schema.find(key);
    if (!spec) {
      std::vector<std::string> valid = schema.names();
      valid.insert(valid.end(), reserved.begin(), reserved.end());
      std::string message = "unknown key '" + printable(key) + "'";
      const std::string hint = did_you_mean(key, closest_match(key, valid));
      if (!hint.empty()) {
        message += hint;
      } else if (valid.empty()) {
        message += "; this section takes no keys";
      } else {
        message += "; valid keys are " + join_alternatives(valid);
      }
      YAML::Node key_node;
      for (const auto& kv : node) {
        if (kv.first.IsScalar() && kv.first.Scalar() == key) key_node = kv.first;
      }
      throw InputError(location(key_node, key_path), key_path, message);
    }
    params.set(key, parse_value(value, key_path, *spec), location(value, key_path));
  }
  for (const auto& spec : schema.params()) {
    if (params.find(spec.name)) continue;
    if (!spec.default_value) {
      throw InputError(params.section_where(), path + "." + spec.name,
                       "missing required key (expected " + spec.expectation() + ")");
    }
    params.set(spec.name, *spec.default_value, params.section_where(), false);
  }
  // Keep the schema's order, so the resolved config reads like the documentation.
  Params ordered(path, params.section_where());
  for (const auto& spec : schema.params()) {
    const auto* e = params.find(spec.name);
    ordered.set(e->name, e->value, e->where, e->given);
  }
  return ordered;
}

}  // namespace marl
