#include <png.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

#include "png16/png16.hpp"

namespace {

std::string temp_path(const std::string& name) {
  return "/tmp/dodge_test_png16_" + std::to_string(getpid()) + "_" + name;
}

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

// An 8-bit grayscale PNG written with libpng directly, to check that read() refuses it.
void write_8bit_png(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  REQUIRE(f != nullptr);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, f);
  png_set_IHDR(png, info, 4, 2, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  unsigned char row[4] = {1, 2, 3, 4};
  png_write_row(png, row);
  png_write_row(png, row);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
}

}  // namespace

TEST_CASE("16-bit PNG depth frames round-trip exactly, with a padded stride") {
  const int width = 37, height = 11, stride = 41;
  std::vector<std::uint16_t> pixels(stride * height, 0xBEEF);
  std::mt19937_64 rng(3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) pixels[v * stride + u] = static_cast<std::uint16_t>(rng());
  pixels[0] = 0;       // no data
  pixels[1] = 65535;   // saturated
  const std::string path = temp_path("roundtrip.png");
  std::string error;
  REQUIRE(dodge::png16::write(path, pixels.data(), width, height, stride, error));
  REQUIRE_FALSE(file_exists(path + ".partial"));
  dodge::png16::Image image;
  REQUIRE(dodge::png16::read(path, image, error));
  REQUIRE(image.width == width);
  REQUIRE(image.height == height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) REQUIRE(image.pixels[v * width + u] == pixels[v * stride + u]);
  std::remove(path.c_str());
}

TEST_CASE("bad PNG input gets one message naming the file and the problem") {
  dodge::png16::Image image;
  std::string error;
  SECTION("missing file") {
    const std::string path = temp_path("missing.png");
    REQUIRE_FALSE(dodge::png16::read(path, image, error));
    REQUIRE(error.find(path) != std::string::npos);
    REQUIRE(error.find("cannot open") != std::string::npos);
  }
  SECTION("not a PNG") {
    const std::string path = temp_path("text.png");
    std::ofstream(path) << "hello, not a png\n";
    REQUIRE_FALSE(dodge::png16::read(path, image, error));
    REQUIRE(error.find("not a PNG") != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("8-bit PNG") {
    const std::string path = temp_path("eight.png");
    write_8bit_png(path);
    REQUIRE_FALSE(dodge::png16::read(path, image, error));
    REQUIRE(error.find("8-bit") != std::string::npos);
    REQUIRE(error.find(path) != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("truncated PNG") {
    const std::uint16_t px[16] = {1, 2, 3};
    const std::string path = temp_path("trunc.png");
    REQUIRE(dodge::png16::write(path, px, 4, 4, 4, error));
    std::string bytes;
    {
      std::ifstream in(path, std::ios::binary);
      bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    std::ofstream(path, std::ios::binary).write(bytes.data(), 40);
    REQUIRE_FALSE(dodge::png16::read(path, image, error));
    REQUIRE(error.find(path) != std::string::npos);
    std::remove(path.c_str());
  }
  SECTION("a failed write leaves nothing behind") {
    const std::uint16_t px[4] = {1, 2, 3, 4};
    const std::string path = "/nonexistent-dir-for-dodge/frame.png";
    REQUIRE_FALSE(dodge::png16::write(path, px, 2, 2, 2, error));
    REQUIRE(error.find("cannot open") != std::string::npos);
    REQUIRE_FALSE(file_exists(path));
    REQUIRE_FALSE(dodge::png16::write(temp_path("x.png"), px, 2, 2, 1, error));  // stride < width
  }
}
