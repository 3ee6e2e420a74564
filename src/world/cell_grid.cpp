#include <algorithm>
#include <cmath>

#include "stigmergy/world.hpp"

namespace stigmergy {

void CellGrid::reset(double width_m, double height_m, double cell, int items) {
  cell_m = cell;
  cols = std::max(1, static_cast<int>(std::ceil(width_m / cell_m)));
  rows = std::max(1, static_cast<int>(std::ceil(height_m / cell_m)));
  head.assign(static_cast<std::size_t>(cols) * rows, -1);
  next.assign(items, -1);
  cell_of.assign(items, -1);
}

int CellGrid::cell_index(double x_m, double y_m) const {
  // Points on or beyond the arena's edge go to the border cells.
  const int cx = std::clamp(static_cast<int>(std::floor(x_m / cell_m)), 0, cols - 1);
  const int cy = std::clamp(static_cast<int>(std::floor(y_m / cell_m)), 0, rows - 1);
  return cy * cols + cx;
}

void CellGrid::insert(int item, double x_m, double y_m) {
  const int c = cell_index(x_m, y_m);
  next[item] = head[c];
  head[c] = item;
  cell_of[item] = c;
}

void CellGrid::remove(int item) {
  const int c = cell_of[item];
  if (c < 0) return;
  int* link = &head[c];
  while (*link != item) link = &next[*link];
  *link = next[item];
  next[item] = -1;
  cell_of[item] = -1;
}

void CellGrid::clear() {
  std::fill(head.begin(), head.end(), -1);
  std::fill(next.begin(), next.end(), -1);
  std::fill(cell_of.begin(), cell_of.end(), -1);
}

}  // namespace stigmergy
