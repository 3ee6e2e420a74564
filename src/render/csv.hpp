// Reading back the CSV files that stigmergy writes (quoted fields as RFC 4180), for figures and reports.
#pragma once

#include <string>
#include <vector>

namespace stigmergy {

struct Csv {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // blank lines skipped; each row as long as the header

  // The index of a column, or -1.
  int find(const std::string& name) const;
  // The index of a column; throws InputError naming the file when it is absent.
  int column(const std::string& name) const;
  // A cell as a number; throws InputError naming the file, row and column when it is not one.
  double number(std::size_t row, int column) const;
};

// Throws InputError when the file cannot be read or a row's width differs from the header's.
Csv read_csv(const std::string& path);

// The whole file, or throws InputError naming it.
std::string read_whole_file(const std::string& path);

}  // namespace stigmergy
