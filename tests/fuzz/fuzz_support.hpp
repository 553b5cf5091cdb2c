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

namespace marl::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

inline std::filesystem::path as_file(const std::uint8_t* data, std::size_t size,
                                     const char* suffix) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("marl-fuzz-" + std::to_string(::getpid()) + suffix);
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

}  // namespace marl::fuzz
