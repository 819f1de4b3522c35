// SPDX-License-Identifier: MIT
// PNG output through libpng's simplified API (no setjmp in our code).
#include "slam2d/core/rgb_image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"

namespace slam2d {

RgbImage::RgbImage(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || static_cast<double>(width) * height * 3 > 2e9) {
    throw Error("RGB image of " + std::to_string(width) + " x " + std::to_string(height) +
                " pixels: each side must be at least 1 and the pixels at most 2e9 bytes");
  }
  rgb_.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) std::memcpy(&rgb_[i], background.data(), 3);
}

void RgbImage::Set(int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  std::memcpy(&rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3], c.data(), 3);
}

Rgb RgbImage::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width_ + x) * 3;
  return {rgb_[i], rgb_[i + 1], rgb_[i + 2]};
}

void RgbImage::DrawLine(double x0, double y0, double x1, double y1, const Rgb& c, int thickness) {
  ForEachLinePixel(width_, height_, x0, y0, x1, y1, thickness, [&](int x, int y) { Set(x, y, c); });
}

std::string EncodePng(const RgbImage& rgb) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(rgb.width());
  image.height = static_cast<png_uint_32>(rgb.height());
  image.format = PNG_FORMAT_RGB;
  // The first call sizes the buffer, the second fills it.
  png_alloc_size_t bytes = 0;
  std::string out;
  for (int pass = 0; pass < 2; ++pass) {
    if (!png_image_write_to_memory(&image, pass == 0 ? nullptr : out.data(), &bytes, 0,
                                   rgb.pixels().data(), 0, nullptr)) {
      const std::string msg = image.message;
      png_image_free(&image);
      throw Error("PNG encoding failed (libpng: " + msg + ")");
    }
    if (pass == 0) out.assign(bytes, '\0');
  }
  out.resize(bytes);
  return out;
}

void WritePng(const std::string& path, const RgbImage& image) {
  std::string png;
  try {
    png = EncodePng(image);
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
  WriteBytesAtomically(path, png);
}

}  // namespace slam2d
