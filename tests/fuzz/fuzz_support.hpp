#pragma once

// Helpers of the libFuzzer targets: the input as text, and as a file for the loaders that take a
// path (one file per process, rewritten for every input).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace marl::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The process's input file, removed when the process exits: a run of the fuzzers leaves nothing
// behind in the temporary directory.
struct FuzzFile {
  std::filesystem::path path;
  ~FuzzFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

inline std::filesystem::path as_file(const std::uint8_t* data, std::size_t size,
                                     const char* suffix) {
  static const FuzzFile file{std::filesystem::temp_directory_path() /
                             ("marl-fuzz-" + std::to_string(::getpid()) + suffix)};
  std::ofstream(file.path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file.path;
}

}  // namespace marl::fuzz
