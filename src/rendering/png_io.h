// Owns images in memory and as PNG files: 8-bit RGB, rows top-down.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace nr {

struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // width * height * 3, first row is the top of the picture
  const uint8_t* pixel(int x, int y) const {
    return rgb.data() +
           3 * (static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x));
  }
};

// Writes whole or not at all: to a temporary file beside `path`, then renamed. Throws on error.
void writePng(const std::string& path, const Image& image);
// Throws std::runtime_error when the file is missing or not a PNG.
Image readPng(const std::string& path);

}  // namespace nr
