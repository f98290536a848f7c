#include "airhunt/reasoning/image_codec.hpp"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

// The only translation unit with the stb implementations; STATIC keeps their symbols private so
// another module that also embeds stb cannot clash at link time.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb/stb_image.h>

namespace airhunt::reasoning {
namespace {

void AppendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* p = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), p, p + size);
}

}  // namespace

Result<std::vector<std::uint8_t>> EncodePng(const Image& image) {
  if (const std::string why = image.Validate(); !why.empty()) return InvalidArgument("image: " + why);
  std::vector<std::uint8_t> out;
  const int ok = stbi_write_png_to_func(AppendBytes, &out, image.width, image.height, 3, image.rgb.data(),
                                        image.width * 3);
  if (ok == 0) return Internal("PNG encoding failed");
  return out;
}

Result<std::vector<std::uint8_t>> EncodeJpeg(const Image& image, int quality) {
  if (const std::string why = image.Validate(); !why.empty()) return InvalidArgument("image: " + why);
  if (quality < 1 || quality > 100) {
    return InvalidArgument("jpeg_quality: " + std::to_string(quality) + " is outside [1, 100]");
  }
  std::vector<std::uint8_t> out;
  const int ok = stbi_write_jpg_to_func(AppendBytes, &out, image.width, image.height, 3, image.rgb.data(), quality);
  if (ok == 0) return Internal("JPEG encoding failed");
  return out;
}

std::string Base64Encode(const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 1) {
    const std::uint32_t v = std::uint32_t{bytes[i]} << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (rest == 2) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

Result<std::string> ImageDataUrl(const Image& image, ImageFormat format, int jpeg_quality) {
  Result<std::vector<std::uint8_t>> bytes =
      format == ImageFormat::kPng ? EncodePng(image) : EncodeJpeg(image, jpeg_quality);
  if (!bytes.ok()) return bytes.status();
  const char* mime = format == ImageFormat::kPng ? "image/png" : "image/jpeg";
  return std::string("data:") + mime + ";base64," + Base64Encode(*bytes);
}

Image DownscaleToFit(const Image& image, int max_side_px) {
  if (max_side_px < 1) throw std::invalid_argument("DownscaleToFit: max_side_px " + std::to_string(max_side_px) + " < 1");
  const int longest = std::max(image.width, image.height);
  Image out;
  if (longest <= max_side_px) {
    out.width = image.width;
    out.height = image.height;
    out.rgb = image.rgb;
    return out;
  }
  // Integer factor so every output pixel averages a whole f x f block (no resampling artefacts).
  const int f = (longest + max_side_px - 1) / max_side_px;
  out.width = std::max(1, image.width / f);
  out.height = std::max(1, image.height / f);
  out.rgb.assign(static_cast<std::size_t>(out.width) * out.height * 3, 0);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        int count = 0;
        for (int dy = 0; dy < f && y * f + dy < image.height; ++dy) {
          for (int dx = 0; dx < f && x * f + dx < image.width; ++dx) {
            sum += image.rgb[(static_cast<std::size_t>(y * f + dy) * image.width + (x * f + dx)) * 3 + c];
            ++count;
          }
        }
        out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] =
            static_cast<std::uint8_t>((sum + count / 2) / count);
      }
    }
  }
  return out;
}

Result<Image> DecodeImage(const std::vector<std::uint8_t>& bytes, const std::string& source_name) {
  int w = 0;
  int h = 0;
  int channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(bytes.data(), static_cast<int>(bytes.size()), &w, &h, &channels, 3);
  if (pixels == nullptr) {
    return ParseError("image '" + source_name + "': cannot decode (" + stbi_failure_reason() +
                      "); PNG and JPEG are supported");
  }
  Image image;
  image.width = w;
  image.height = h;
  image.rgb.assign(pixels, pixels + static_cast<std::size_t>(w) * h * 3);
  stbi_image_free(pixels);
  return image;
}

Result<Image> LoadImageFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open image file '" + path + "'");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return DecodeImage(bytes, path);
}

}  // namespace airhunt::reasoning
