// PuckRows: the floor pucks by rows of cells, for the concentration detectors (world.hpp explains the layout).
#include <algorithm>
#include <cmath>

#include "stigmergy/world.hpp"

namespace stigmergy {

namespace {

// Rows of about this many pucks' area in height (the square side holding that many at the start): a
// detector's cost is the rows an edge crosses plus the pucks it passes within a row's height, and this
// balances the two (issue 11, measured with callgrind). Cells a quarter of that wide: they only tell where
// in a row, sorted by x, to start looking.
constexpr double kRowArea = 16.0;
constexpr int kCellsPerRowHeight = 4;
constexpr int kMaxCellsPerSide = 4096;
// A row gets room for a quarter more pucks than it holds, and at least this many, when filed. Each row is
// sorted by x (the cells in column order, each cell's pucks by x).
constexpr int kMinRowSlack = 8;

int row_slack(int count) { return std::max(kMinRowSlack, count / 4); }

}  // namespace

void PuckRows::reset(double width_m, double height_m, const std::vector<double>& puck_x,
                     const std::vector<double>& puck_y, const std::vector<int>& holder) {
  const int n = static_cast<int>(puck_x.size());
  const double side = std::sqrt(kRowArea * width_m * height_m / std::max(n, 1));
  row_m = std::max(side, height_m / kMaxCellsPerSide);
  inv_row = 1.0 / row_m;
  cell_m = std::max(side / kCellsPerRowHeight, width_m / kMaxCellsPerSide);
  inv_cell = 1.0 / cell_m;
  cols = std::clamp(static_cast<int>(std::ceil(width_m / cell_m)), 1, kMaxCellsPerSide);
  rows = std::clamp(static_cast<int>(std::ceil(height_m / row_m)), 1, kMaxCellsPerSide);
  x_lo_m = 0.0;
  x_hi_m = width_m;
  y_lo_m = 0.0;
  y_hi_m = height_m;
  for (int p = 0; p < n; ++p) {
    x_lo_m = std::min(x_lo_m, puck_x[p]);
    x_hi_m = std::max(x_hi_m, puck_x[p]);
    y_lo_m = std::min(y_lo_m, puck_y[p]);
    y_hi_m = std::max(y_hi_m, puck_y[p]);
  }
  // Enough for any filing: sum over rows of (count + slack) <= n + n / 4 + rows * kMinRowSlack.
  const std::size_t capacity = static_cast<std::size_t>(n) + n / 4 + static_cast<std::size_t>(rows) * kMinRowSlack;
  row_begin.assign(rows + 1, 0);
  cell_start.assign(static_cast<std::size_t>(rows) * (cols + 1), 0);
  rows_below.assign(rows + 1, 0);
  row_edge.assign(rows + 1, 0.0);
  for (int r = 1; r < rows; ++r) row_edge[r] = r * row_m;
  row_edge[0] = y_lo_m;
  row_edge[rows] = y_hi_m;
  x.assign(capacity, 0.0);
  y.assign(capacity, 0.0);
  puck.assign(capacity, -1);
  slot_of.assign(n, -1);
  refile(puck_x, puck_y, holder);
}

void PuckRows::refile(const std::vector<double>& puck_x, const std::vector<double>& puck_y,
                      const std::vector<int>& holder) {
  const int n = static_cast<int>(puck_x.size());
  // A counting sort by cell: counts, then each row's slots with its slack, then the pucks in index order.
  std::fill(cell_start.begin(), cell_start.end(), 0);
  for (int p = 0; p < n; ++p) {
    slot_of[p] = -1;
    if (holder[p] != kFloor) continue;
    ++cell_start[static_cast<std::size_t>(row(puck_y[p])) * (cols + 1) + column(puck_x[p])];
  }
  int next = 0;
  for (int r = 0; r < rows; ++r) {
    row_begin[r] = next;
    int* cells = &cell_start[static_cast<std::size_t>(r) * (cols + 1)];
    int count = 0;
    for (int c = 0; c < cols; ++c) {
      const int in_cell = cells[c];
      cells[c] = next + count;  // for now: where the next puck of cell c goes
      count += in_cell;
    }
    cells[cols] = next + count;
    rows_below[r + 1] = rows_below[r] + count;
    next += count + row_slack(count);
  }
  row_begin[rows] = next;
  for (int p = 0; p < n; ++p) {
    if (holder[p] != kFloor) continue;
    int& at = cell_start[static_cast<std::size_t>(row(puck_y[p])) * (cols + 1) + column(puck_x[p])];
    x[at] = puck_x[p];
    y[at] = puck_y[p];
    puck[at] = p;
    slot_of[p] = at;
    ++at;
  }
  // Each cell's counter now points at the next cell's start: shift them back by one cell.
  for (int r = 0; r < rows; ++r) {
    int* cells = &cell_start[static_cast<std::size_t>(r) * (cols + 1)];
    for (int c = cols - 1; c > 0; --c) cells[c] = cells[c - 1];
    cells[0] = row_begin[r];
    // Each cell's pucks by x, so that the whole row is sorted by x (cells are in column order): an insertion
    // sort, since a cell holds a few pucks (a pile, a few hundred, once in a while).
    for (int q = cells[0] + 1; q < cells[cols]; ++q) {
      const double qx = x[q], qy = y[q];
      const int qp = puck[q];
      int at = q;
      while (at > cells[0] && x[at - 1] > qx) {
        x[at] = x[at - 1];
        y[at] = y[at - 1];
        puck[at] = puck[at - 1];
        --at;
      }
      x[at] = qx;
      y[at] = qy;
      puck[at] = qp;
    }
    for (int q = cells[0]; q < cells[cols]; ++q) slot_of[puck[q]] = q;
  }
}

bool PuckRows::insert(int p, double x_m, double y_m) {
  const int r = row(y_m), c = column(x_m);
  int* cells = &cell_start[static_cast<std::size_t>(r) * (cols + 1)];
  const int end = cells[cols];
  if (end == row_begin[r + 1]) return false;
  // The row stays sorted by x: after every puck of cell c left of it or level with it, and every later
  // puck moves up one slot (a row holds a few hundred pucks at most in a scaled arena).
  int at = cells[c];
  while (at < cells[c + 1] && x[at] <= x_m) ++at;
  for (int q = end; q > at; --q) {
    x[q] = x[q - 1];
    y[q] = y[q - 1];
    puck[q] = puck[q - 1];
    slot_of[puck[q]] = q;
  }
  for (int k = c + 1; k <= cols; ++k) ++cells[k];
  x[at] = x_m;
  y[at] = y_m;
  puck[at] = p;
  slot_of[p] = at;
  for (int k = r + 1; k <= rows; ++k) ++rows_below[k];
  x_lo_m = std::min(x_lo_m, x_m);
  x_hi_m = std::max(x_hi_m, x_m);
  y_lo_m = std::min(y_lo_m, y_m);
  y_hi_m = std::max(y_hi_m, y_m);
  row_edge[0] = y_lo_m;
  row_edge[rows] = y_hi_m;
  return true;
}

void PuckRows::remove(int p) {
  const int at = slot_of[p];
  if (at < 0) return;
  const int r = row(y[at]), c = column(x[at]);
  int* cells = &cell_start[static_cast<std::size_t>(r) * (cols + 1)];
  const int end = cells[cols];
  for (int q = at; q + 1 < end; ++q) {
    x[q] = x[q + 1];
    y[q] = y[q + 1];
    puck[q] = puck[q + 1];
    slot_of[puck[q]] = q;
  }
  for (int k = c + 1; k <= cols; ++k) --cells[k];
  slot_of[p] = -1;
  for (int k = r + 1; k <= rows; ++k) --rows_below[k];
}

}  // namespace stigmergy
