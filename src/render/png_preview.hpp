// A lighter copy of a large PNG, for pages that embed their images (report.html).
#pragma once

#include <string>

namespace stigmergy {

// The PNG at `path` no wider than `max_width_px`: the file's own bytes when it is that narrow (or is not a
// PNG Cairo can read), else a copy scaled down to that width, its aspect kept, with Cairo's good filter,
// which averages the pixels it merges (a 4,000 px swarm snapshot of 5 MB becomes about 1 MB at 1,600 px).
std::string png_preview(const std::string& path, int max_width_px);

}  // namespace stigmergy
