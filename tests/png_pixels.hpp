// A PNG read back with Cairo, pixel by pixel: the tests of the snapshots (bytes in memory) and of the viewer's
// screenshots (files).
#pragma once

#include <cairo.h>

#include <filesystem>
#include <string>

#include "stigmergy/scene_style.hpp"

namespace stigmergy::testing {

class Png {
 public:
  explicit Png(const std::filesystem::path& file);
  explicit Png(const std::string& bytes);
  ~Png();
  Png(const Png&) = delete;
  Png& operator=(const Png&) = delete;

  bool ok() const;
  int width() const;
  int height() const;
  // The pixel that holds the device point (x, y), y down.
  Rgb at(double x, double y) const;

 private:
  cairo_surface_t* surface_ = nullptr;
};

// "(r, g, b)", for failure messages.
std::string str(Rgb c);

}  // namespace stigmergy::testing
