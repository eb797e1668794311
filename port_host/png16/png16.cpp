#include "png16/png16.hpp"

#include <png.h>

#include <cstdio>
#include <memory>

namespace dodge::png16 {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f != nullptr) std::fclose(f);
  }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// libpng reports errors by longjmp; keep its message so the caller can name the problem.
void on_png_error(png_structp png, png_const_charp message) {
  auto* text = static_cast<std::string*>(png_get_error_ptr(png));
  if (text != nullptr) *text = message;
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

bool is_little_endian() {
  const std::uint16_t probe = 1;
  return *reinterpret_cast<const unsigned char*>(&probe) == 1;
}

// The libpng part of read(), free of C++ objects with destructors between setjmp and longjmp.
bool decode(std::FILE* file, Image& out, std::string& problem) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &problem, on_png_error,
                                           on_png_warning);
  if (png == nullptr) {
    problem = "out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    if (problem.empty()) problem = "corrupt PNG";
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int colour = png_get_color_type(png, info);
  if (colour != PNG_COLOR_TYPE_GRAY) {
    problem = "not a single-channel grayscale PNG (depth must be 16-bit grayscale)";
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (bit_depth != 16) {
    problem = std::to_string(bit_depth) + "-bit PNG (depth must be 16-bit grayscale)";
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (width == 0 || height == 0 || width > 16384 || height > 16384) {
    problem = "implausible image size";
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (is_little_endian()) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_read_update_info(png, info);
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.pixels.assign(static_cast<std::size_t>(width) * height, 0);
  for (png_uint_32 row = 0; row < height; ++row)
    png_read_row(png, reinterpret_cast<png_bytep>(out.pixels.data() + row * width), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

bool encode(std::FILE* file, const std::uint16_t* pixels, int width, int height, int stride,
            std::string& problem) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &problem, on_png_error,
                                            on_png_warning);
  if (png == nullptr) {
    problem = "out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    if (problem.empty()) problem = "PNG encoding failed";
    return false;
  }
  png_init_io(png, file);
  // Depth compresses well with the Paeth/up filters; level 6 is libpng's balance of size and time.
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 16,
               PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (is_little_endian()) png_set_swap(png);
  for (int row = 0; row < height; ++row)
    png_write_row(png, reinterpret_cast<png_const_bytep>(pixels + static_cast<long>(row) * stride));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

bool read(const std::string& path, Image& out, std::string& error) {
  File file(std::fopen(path.c_str(), "rb"));
  if (!file) {
    error = path + ": cannot open for reading";
    return false;
  }
  unsigned char signature[8] = {};
  if (std::fread(signature, 1, 8, file.get()) != 8 || png_sig_cmp(signature, 0, 8) != 0) {
    error = path + ": not a PNG file";
    return false;
  }
  std::rewind(file.get());
  std::string problem;
  if (!decode(file.get(), out, problem)) {
    error = path + ": " + problem;
    return false;
  }
  return true;
}

bool write(const std::string& path, const std::uint16_t* pixels, int width, int height, int stride,
           std::string& error) {
  if (pixels == nullptr || width <= 0 || height <= 0 || stride < width) {
    error = path + ": invalid image (null data, empty size or stride < width)";
    return false;
  }
  const std::string partial = path + ".partial";
  bool written = false;
  {
    File file(std::fopen(partial.c_str(), "wb"));
    if (!file) {
      error = partial + ": cannot open for writing";
      return false;
    }
    std::string problem;
    written = encode(file.get(), pixels, width, height, stride, problem);
    if (!written) error = path + ": " + problem;
    if (written && std::fflush(file.get()) != 0) {
      error = path + ": write failed (disk full?)";
      written = false;
    }
  }
  if (!written) {
    std::remove(partial.c_str());
    return false;
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    error = path + ": cannot rename the finished file into place";
    return false;
  }
  return true;
}

}  // namespace dodge::png16
