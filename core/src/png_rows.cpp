// SPDX-License-Identifier: MIT
// PNG output a row at a time through libpng's row API. libpng reports errors by longjmp: the
// one setjmp is in WriteRowsOrJump, which holds no object of its own across the libpng calls.
#include <png.h>

#include <csetjmp>
#include <ostream>
#include <string>
#include <vector>

#include "slam2d/core/atomic_file.h"
#include "slam2d/core/error.h"
#include "slam2d/core/rgb_image.h"

namespace slam2d {
namespace {

using RowFn = std::function<void(int y, std::uint8_t* rgb)>;

struct PngWriter {
  png_structp png = nullptr;
  png_infop info = nullptr;
  char error[256] = "";
  ~PngWriter() { png_destroy_write_struct(&png, &info); }
};

extern "C" void OnPngError(png_structp png, png_const_charp message) {
  auto* w = static_cast<PngWriter*>(png_get_error_ptr(png));
  std::snprintf(w->error, sizeof w->error, "%s", message);
  png_longjmp(png, 1);
}

extern "C" void OnPngWarning(png_structp, png_const_charp) {}

extern "C" void OnPngWrite(png_structp png, png_bytep data, png_size_t length) {
  static_cast<std::ostream*>(png_get_io_ptr(png))
      ->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
}

extern "C" void OnPngFlush(png_structp png) { static_cast<std::ostream*>(png_get_io_ptr(png))->flush(); }

/// The libpng calls; false when libpng jumped back with an error.
bool WriteRowsOrJump(PngWriter* w, int width, int height, const RowFn* fill, std::uint8_t* row) {
  if (setjmp(png_jmpbuf(w->png))) return false;
  png_set_IHDR(w->png, w->info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(w->png, w->info);
  for (int y = 0; y < height; ++y) {
    (*fill)(y, row);
    png_write_row(w->png, row);
  }
  png_write_end(w->png, nullptr);
  return true;
}

}  // namespace

void WritePngRows(const std::string& path, int width, int height, const RowFn& row) {
  if (width <= 0 || height <= 0 || width > 1'000'000 || height > 1'000'000) {
    throw Error(path + ": PNG of " + std::to_string(width) + " x " + std::to_string(height) +
                " pixels: each side must be 1 .. 1,000,000");
  }
  WriteFileAtomically(path, [&](std::ostream& os) {
    PngWriter w;
    w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &w, OnPngError, OnPngWarning);
    if (w.png != nullptr) w.info = png_create_info_struct(w.png);
    if (w.png == nullptr || w.info == nullptr) throw Error(path + ": libpng could not start");
    png_set_write_fn(w.png, &os, OnPngWrite, OnPngFlush);
    std::vector<std::uint8_t> buffer(static_cast<std::size_t>(width) * 3);
    if (!WriteRowsOrJump(&w, width, height, &row, buffer.data())) {
      throw Error(path + ": PNG encoding failed (libpng: " + w.error + ")");
    }
  });
}

}  // namespace slam2d
