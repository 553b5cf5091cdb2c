#include "render/media.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <stdexcept>

#ifndef MARL_MEDIA_MODULE
#define MARL_MEDIA_MODULE "libmarl_media.so"
#endif
#ifndef MARL_MEDIA_INSTALLED
#define MARL_MEDIA_INSTALLED "../lib/marl-run/libmarl_media.so"
#endif

namespace marl::render {
namespace {

struct Loaded {
  const MediaWriters* writers = nullptr;
  std::string error;
};

std::filesystem::path program_folder() {
  std::array<char, 4096> buffer{};
  const ssize_t n = readlink("/proc/self/exe", buffer.data(), buffer.size() - 1);
  if (n <= 0) return {};
  return std::filesystem::path(std::string(buffer.data(), static_cast<std::size_t>(n)))
      .parent_path();
}

const Loaded& load() {
  static const Loaded loaded = [] {
    Loaded l;
    // Beside the program first (a copied build), then where `cmake --install` put it relative
    // to the installed program, then where this build put it.
    const std::filesystem::path folder = program_folder();
    std::string reasons;
    for (const std::filesystem::path& candidate :
         {folder.empty() ? folder : folder / "libmarl_media.so",
          folder.empty() ? folder : (folder / MARL_MEDIA_INSTALLED).lexically_normal(),
          std::filesystem::path(MARL_MEDIA_MODULE)}) {
      if (candidate.empty()) continue;
      void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        reasons += std::string(reasons.empty() ? "" : "; ") + dlerror();
        continue;
      }
      using Entry = const MediaWriters* (*)();
      if (auto entry = reinterpret_cast<Entry>(dlsym(handle, "marl_media_writers"))) {
        l.writers = entry();
        return l;
      }
      reasons += std::string(reasons.empty() ? "" : "; ") + candidate.string() +
                 " has no marl_media_writers";
    }
    l.error =
        "cannot load the video and PNG writers (libmarl_media.so, built with marl-run; it "
        "needs libopencv-videoio and libopencv-imgcodecs): " +
        reasons;
    return l;
  }();
  return loaded;
}

}  // namespace

const MediaWriters& media_writers() {
  const Loaded& l = load();
  if (!l.writers) throw std::runtime_error(l.error);
  return *l.writers;
}

std::string media_unavailable() {
  return load().error;
}

}  // namespace marl::render
