#include "airhunt/core/input_file.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace airhunt {

Status CheckInputFile(const std::string& path, std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found || (ec && st.type() == fs::file_type::none)) {
    return NotFound(fmt::format("{} '{}' does not exist", what, path));
  }
  if (st.type() == fs::file_type::directory) {
    return InvalidArgument(fmt::format("{} '{}' is a directory, not a file", what, path));
  }
  return Status::Ok();
}

Status CheckInputFile(const std::string& path, std::string_view what, std::uint64_t max_bytes) {
  AIRHUNT_RETURN_IF_ERROR(CheckInputFile(path, what));
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Status::Ok();
  const std::uint64_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    return InvalidArgument(fmt::format("{} '{}' is {} bytes, more than the {} this reader accepts", what, path, size,
                                       max_bytes));
  }
  return Status::Ok();
}

}  // namespace airhunt
