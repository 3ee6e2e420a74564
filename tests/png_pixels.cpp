#include "png_pixels.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>

namespace stigmergy::testing {

Png::Png(const std::filesystem::path& file) : surface_(cairo_image_surface_create_from_png(file.c_str())) {}

Png::Png(const std::string& bytes) {
  struct Reader {
    const std::string* bytes;
    std::size_t at = 0;
  } reader{&bytes};
  surface_ = cairo_image_surface_create_from_png_stream(
      [](void* closure, unsigned char* data, unsigned int length) {
        auto* r = static_cast<Reader*>(closure);
        if (r->at + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
        std::memcpy(data, r->bytes->data() + r->at, length);
        r->at += length;
        return CAIRO_STATUS_SUCCESS;
      },
      &reader);
}

Png::~Png() { cairo_surface_destroy(surface_); }

bool Png::ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
int Png::width() const { return cairo_image_surface_get_width(surface_); }
int Png::height() const { return cairo_image_surface_get_height(surface_); }

Rgb Png::at(double x, double y) const {
  cairo_surface_flush(surface_);
  const unsigned char* data = cairo_image_surface_get_data(surface_);
  const int stride = cairo_image_surface_get_stride(surface_);
  const int px = static_cast<int>(std::floor(x)), py = static_cast<int>(std::floor(y));
  // Cairo's RGB24 and ARGB32 pixels are native-endian 32-bit words 0xAARRGGBB.
  std::uint32_t word;
  std::memcpy(&word, data + py * stride + px * 4, 4);
  return {static_cast<std::uint8_t>(word >> 16), static_cast<std::uint8_t>(word >> 8), static_cast<std::uint8_t>(word)};
}

std::string str(Rgb c) { return fmt::format("({}, {}, {})", c.r, c.g, c.b); }

}  // namespace stigmergy::testing
