#pragma once
/// @file
/// Image encoding for VLM requests: PNG/JPEG bytes (stb_image_write), base64 and data URLs, a
/// box-filter downscale to bound upload size, and PNG/JPEG decoding (for the command line).

#include <cstdint>
#include <string>
#include <vector>

#include "airhunt/core/status.hpp"
#include "airhunt/reasoning/vlm_types.hpp"

namespace airhunt::reasoning {

enum class ImageFormat { kPng, kJpeg };

/// PNG bytes of an RGB8 image; kInvalidArgument when the image is malformed.
Result<std::vector<std::uint8_t>> EncodePng(const Image& image);
/// JPEG bytes; quality in [1, 100].
Result<std::vector<std::uint8_t>> EncodeJpeg(const Image& image, int quality);

/// Standard base64 (RFC 4648, with '=' padding).
[[nodiscard]] std::string Base64Encode(const std::vector<std::uint8_t>& bytes);

/// "data:image/png;base64,..." or "data:image/jpeg;base64,...".
Result<std::string> ImageDataUrl(const Image& image, ImageFormat format, int jpeg_quality);

/// The image shrunk by an integer box filter so that neither side exceeds max_side_px (a copy of
/// the pixels when it already fits; labels are dropped, since a real back end never reads them).
/// Throws std::invalid_argument when max_side_px < 1.
[[nodiscard]] Image DownscaleToFit(const Image& image, int max_side_px);

/// Decodes PNG or JPEG bytes to RGB8; kParseError naming `source_name` when they do not decode.
Result<Image> DecodeImage(const std::vector<std::uint8_t>& bytes, const std::string& source_name);
/// Reads and decodes an image file; kNotFound when it cannot be opened.
Result<Image> LoadImageFile(const std::string& path);

}  // namespace airhunt::reasoning
