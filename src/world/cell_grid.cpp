#include <algorithm>
#include <cmath>

#include "stigmergy/world.hpp"

namespace stigmergy {

void CellGrid::reset(double width_m, double height_m, double cell, int items) {
  cell_m = cell;
  inv_cell = 1.0 / cell;
  cols = std::max(1, static_cast<int>(std::ceil(width_m / cell_m)));
  rows = std::max(1, static_cast<int>(std::ceil(height_m / cell_m)));
  head.assign(static_cast<std::size_t>(cols) * rows, -1);
  next.assign(items, -1);
  cell_of.assign(items, -1);
  ++insertions;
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

void CellGrid::update(int item, double x_m, double y_m) {
  ++insertions;  // an item moved, even within its cell: a cached "nothing near" no longer holds
  if (cell_index(x_m, y_m) == cell_of[item]) return;
  remove(item);
  insert(item, x_m, y_m);
}

void CellGrid::clear() {
  ++insertions;  // a cleared grid is refilled by insert(); count the clearing too, to be safe
  std::fill(head.begin(), head.end(), -1);
  std::fill(next.begin(), next.end(), -1);
  std::fill(cell_of.begin(), cell_of.end(), -1);
}

}  // namespace stigmergy
