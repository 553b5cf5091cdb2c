#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

#include "core/error.hpp"
#include "core/schema.hpp"

namespace marl {

/// The largest config file read (a config is a page of YAML; this stops /dev/zero and the like).
inline constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;

/// One YAML config plus the command-line overrides applied to it, keeping track of where every
/// value came from so that each error can name its file, line, column and key path.
class ConfigDocument {
 public:
  /// Throws InputError for a missing, unreadable, non-regular or oversized file, a YAML syntax
  /// error, more than one YAML document, or a top level that is not a mapping.
  static ConfigDocument from_file(const std::filesystem::path& path);
  /// `display_name` stands for the file in messages; relative paths resolve against `base_dir`.
  static ConfigDocument from_string(std::string_view text, std::string display_name,
                                    std::filesystem::path base_dir);

  /// Applies one Hydra-style override, "key.path=value"; the value is parsed as YAML. Creates
  /// missing mappings on the way; unknown keys are caught later by validation like any other.
  /// Messages about it name it "`source` 'key.path=value'".
  void apply_override(std::string_view assignment,
                      std::string_view source = "command line override");

  /// The whole document, overrides applied.
  const YAML::Node& root() const { return root_; }
  /// The name that stands for the file in messages.
  const std::string& display_name() const { return display_name_; }

  /// Where the node at `path` ("algorithm.gamma") was written: its file position, or the
  /// command-line override that set it or one of its parents.
  SourceLocation location(const YAML::Node& node, std::string_view path) const;

  /// Checks every key of the mapping `node` (found at `path`) against `schema` and returns the
  /// typed values, defaults filled in. Keys in `reserved` (such as `type`) are left to the caller.
  /// A null node counts as an empty mapping.
  Params validate_section(const YAML::Node& node, const std::string& path, const Schema& schema,
                          std::span<const std::string> reserved = {}) const;

  /// The keys of a mapping in document order; a duplicate key or a non-scalar key is an error.
  std::vector<std::pair<std::string, YAML::Node>> mapping_entries(const YAML::Node& node,
                                                                  const std::string& path) const;

 private:
  ConfigDocument(YAML::Node root, std::string display_name, std::filesystem::path base_dir);

  const std::string* override_for(std::string_view path) const;
  Value parse_value(const YAML::Node& node, const std::string& path, const ParamSpec& spec) const;

  YAML::Node root_;
  std::string display_name_;
  std::filesystem::path base_dir_;
  std::map<std::string, std::string, std::less<>> overrides_;  ///< dotted path -> argument text
};

}  // namespace marl
