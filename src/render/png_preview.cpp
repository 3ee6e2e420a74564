// png_preview(): a PNG scaled down by Cairo for embedding (issue 11: a report readable at 10,000 robots).
#include "render/png_preview.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "render/cairo_util.hpp"
#include "render/csv.hpp"

namespace stigmergy {

std::string png_preview(const std::string& path, int max_width_px) {
  SurfacePtr full(cairo_image_surface_create_from_png(path.c_str()));
  const int width = cairo_image_surface_get_width(full.get()), height = cairo_image_surface_get_height(full.get());
  if (cairo_surface_status(full.get()) != CAIRO_STATUS_SUCCESS || width <= max_width_px || max_width_px < 1)
    return read_whole_file(path);
  const double scale = static_cast<double>(max_width_px) / width;
  const int small_height = std::max(1, static_cast<int>(std::lround(height * scale)));
  SurfacePtr small(cairo_image_surface_create(CAIRO_FORMAT_RGB24, max_width_px, small_height));
  {
    ContextPtr cr(cairo_create(small.get()));
    cairo_scale(cr.get(), scale, scale);
    cairo_set_source_surface(cr.get(), full.get(), 0.0, 0.0);
    cairo_pattern_set_filter(cairo_get_source(cr.get()), CAIRO_FILTER_GOOD);
    cairo_pattern_set_extend(cairo_get_source(cr.get()), CAIRO_EXTEND_PAD);  // no dark fringe at the edges
    cairo_paint(cr.get());
    check_cairo(cairo_status(cr.get()), "scaling a PNG down");
  }
  std::string bytes;
  check_cairo(cairo_surface_write_to_png_stream(small.get(), append_bytes, &bytes), "encoding a PNG");
  return bytes;
}

}  // namespace stigmergy
