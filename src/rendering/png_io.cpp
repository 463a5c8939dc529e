#include "rendering/png_io.h"

#include <png.h>

#include <cerrno>
#include <cstdio>
#include <stdexcept>

#include "core/run_errors.h"
#include "io/atomic_file.h"

namespace nr {

void writePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3)
    throw std::runtime_error(path + ": image has no pixels or the wrong size");
  AtomicFile out(path);
  FILE* f = std::fopen(out.tempPath().c_str(), "wb");
  if (!f) throw EnvironmentError::writing(path, errno);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  // libpng stops at its first failed fwrite; errno is then that write's reason (a full disk).
  errno = 0;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    const int error = errno;
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    if (error != 0) throw EnvironmentError::writing(path, error);
    throw std::runtime_error(path + ": PNG encoding failed");
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(image.pixel(0, y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  // Buffered bytes reach the disk only here: a full disk shows at the close.
  if (std::fclose(f) != 0) throw EnvironmentError::writing(path, errno);
  out.commit();
}

Image readPng(const std::string& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&img, path.c_str()))
    throw std::runtime_error(path + ": not a readable PNG");
  img.format = PNG_FORMAT_RGB;
  Image out;
  out.width = static_cast<int>(img.width);
  out.height = static_cast<int>(img.height);
  out.rgb.resize(PNG_IMAGE_SIZE(img));
  if (!png_image_finish_read(&img, nullptr, out.rgb.data(), 0, nullptr)) {
    png_image_free(&img);
    throw std::runtime_error(path + ": PNG decoding failed");
  }
  return out;
}

}  // namespace nr
