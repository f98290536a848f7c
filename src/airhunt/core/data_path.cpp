#include "airhunt/core/data_path.hpp"

#include <filesystem>
#include <mutex>

namespace airhunt {
namespace {

namespace fs = std::filesystem;

std::mutex& OverrideMutex() {
  static std::mutex m;
  return m;
}

std::string& OverrideDirectory() {
  static std::string dir;
  return dir;
}

bool IsDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

fs::path InstalledDataDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  return (exe.parent_path() / ".." / "share" / "airhunt").lexically_normal();
}

}  // namespace

void SetDataDirectory(std::string directory) {
  std::lock_guard lock(OverrideMutex());
  while (directory.size() > 1 && directory.back() == '/') directory.pop_back();
  OverrideDirectory() = std::move(directory);
}

std::string DataDirectory() {
  {
    std::lock_guard lock(OverrideMutex());
    if (!OverrideDirectory().empty()) return OverrideDirectory();
  }
  const fs::path installed = InstalledDataDirectory();
  if (!installed.empty() && IsDirectory(installed)) return installed.string();
#ifdef AIRHUNT_SOURCE_DATA_DIR
  if (IsDirectory(AIRHUNT_SOURCE_DATA_DIR)) return AIRHUNT_SOURCE_DATA_DIR;
#endif
  return installed.empty() ? std::string("share/airhunt") : installed.string();
}

std::string DataFilePath(std::string_view relative) { return DataDirectory() + "/" + std::string(relative); }

}  // namespace airhunt
