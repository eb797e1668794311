#pragma once
// 16-bit grayscale PNG depth frames (RealSense convention: one uint16 per pixel, 0 = no data).
// Every failure comes back as false with a one-line message naming the file and the problem.
#include <cstdint>
#include <string>
#include <vector>

namespace dodge::png16 {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> pixels;  // row-major, stride = width
};

// Reads a 16-bit, single-channel PNG. Rejects 8-bit, colour, palette or alpha images.
bool read(const std::string& path, Image& out, std::string& error);

// Writes pixels (stride in elements) as a 16-bit grayscale PNG. The file appears complete or not
// at all: it is written under a temporary name and renamed.
bool write(const std::string& path, const std::uint16_t* pixels, int width, int height, int stride,
           std::string& error);

}  // namespace dodge::png16
