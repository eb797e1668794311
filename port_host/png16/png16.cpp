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

// Why decode() failed. Plain values only: between setjmp and longjmp no object with a
// destructor or heap storage may be touched (-Wclobbered), so the message is built afterwards.
struct DecodeProblem {
  const char* what = nullptr;
  int bit_depth = 0;
};

// The libpng part of read(), free of C++ objects with destructors between setjmp and longjmp.
// `out` is sized before setjmp's scope is entered again only through plain pointers.
bool decode(std::FILE* file, Image& out, DecodeProblem& problem, std::string& png_message) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &png_message, on_png_error,
                                           on_png_warning);
  if (png == nullptr) {
    problem.what = "out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    problem.what = "out of memory";
    return false;
  }
  png_uint_32 width = 0, height = 0;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    problem.what = "corrupt PNG";
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  width = png_get_image_width(png, info);
  height = png_get_image_height(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int colour = png_get_color_type(png, info);
  if (colour != PNG_COLOR_TYPE_GRAY) {
    problem.what = "not a single-channel grayscale PNG (depth must be 16-bit grayscale)";
  } else if (bit_depth != 16) {
    problem.what = "-bit PNG (depth must be 16-bit grayscale)";
    problem.bit_depth = bit_depth;
  } else if (width == 0 || height == 0 || width > 16384 || height > 16384) {
    problem.what = "implausible image size";
  }
  if (problem.what != nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (is_little_endian()) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_read_update_info(png, info);
  std::uint16_t* pixels = out.pixels.data();  // sized by the caller from read_header()
  if (out.pixels.size() != static_cast<std::size_t>(width) * height) {
    png_destroy_read_struct(&png, &info, nullptr);
    problem.what = "image size changed while reading";
    return false;
  }
  for (png_uint_32 row = 0; row < height; ++row)
    png_read_row(png, reinterpret_cast<png_bytep>(pixels + row * width), nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  return true;
}

// Reads only the IHDR size, so the pixel buffer can be allocated before decode()'s setjmp.
bool read_size(std::FILE* file, png_uint_32& width, png_uint_32& height) {
  unsigned char header[24] = {};
  if (std::fread(header, 1, sizeof header, file) != sizeof header) return false;
  std::rewind(file);
  if (header[12] != 'I' || header[13] != 'H' || header[14] != 'D' || header[15] != 'R') return false;
  width = (png_uint_32(header[16]) << 24) | (png_uint_32(header[17]) << 16) |
          (png_uint_32(header[18]) << 8) | png_uint_32(header[19]);
  height = (png_uint_32(header[20]) << 24) | (png_uint_32(header[21]) << 16) |
           (png_uint_32(header[22]) << 8) | png_uint_32(header[23]);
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
  png_uint_32 width = 0, height = 0;
  if (!read_size(file.get(), width, height)) {
    error = path + ": corrupt PNG (no IHDR)";
    return false;
  }
  if (width > 16384 || height > 16384) {
    error = path + ": implausible image size";
    return false;
  }
  out.pixels.assign(static_cast<std::size_t>(width) * height, 0);
  DecodeProblem problem;
  std::string png_message;
  if (!decode(file.get(), out, problem, png_message)) {
    error = path + ": ";
    if (problem.bit_depth != 0) error += std::to_string(problem.bit_depth);
    error += problem.what;
    if (!png_message.empty()) error += " (" + png_message + ")";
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
