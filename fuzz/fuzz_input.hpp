#pragma once
// Shared by the fuzz targets (fuzz/README.md): the input as a string, splitting one input into
// parts, and scratch files for parsers that read paths.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace airhunt::fuzz {

inline std::string AsString(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Splits `text` at every "\n=====\n" (so one seed file can hold a scene's JSON and its mesh).
inline std::vector<std::string> SplitParts(const std::string& text, std::size_t max_parts) {
  static constexpr std::string_view kSeparator = "\n=====\n";
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (parts.size() + 1 < max_parts) {
    const std::size_t at = text.find(kSeparator, begin);
    if (at == std::string::npos) break;
    parts.push_back(text.substr(begin, at - begin));
    begin = at + kSeparator.size();
  }
  parts.push_back(text.substr(begin));
  while (parts.size() < max_parts) parts.emplace_back();
  return parts;
}

// A per-process scratch directory (in /dev/shm when there is one: the readers take paths).
inline const std::filesystem::path& ScratchDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path base = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    std::filesystem::path d = base / ("airhunt_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline std::string WriteScratch(const std::string& name, const std::string& bytes) {
  const std::filesystem::path p = ScratchDir() / name;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  return p.string();
}

}  // namespace airhunt::fuzz
