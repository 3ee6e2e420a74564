#include "render/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "stigmergy/error.hpp"

namespace stigmergy {

namespace {

// Fields separated by commas; a field in double quotes may hold commas, and "" stands for a quote (RFC 4180,
// as csv_field writes the claims' figures).
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty()) {
      quoted = true;
    } else if (c == ',') {
      out.push_back(std::move(field));
      field.clear();
    } else {
      field += c;
    }
  }
  out.push_back(std::move(field));
  return out;
}

}  // namespace

int Csv::find(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

int Csv::column(const std::string& name) const {
  const int i = find(name);
  if (i < 0) throw InputError(Problem{path, name, "", "a column of this name is needed"});
  return i;
}

double Csv::number(std::size_t row, int column) const {
  const std::string& cell = rows.at(row).at(column);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc() || end != cell.data() + cell.size())
    throw InputError(Problem{fmt::format("{}, row {}", path, row + 2), header.at(column), cell, "a number"});
  return v;
}

std::string read_whole_file(const std::string& path) {
  // A directory opens as a stream that reads nothing, and a FIFO may never end: both would pass for a file.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) throw InputError(Problem{path, "", "", "is a directory, not a file"});
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(Problem{path, "", "", "is not a regular file"});
  errno = 0;
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (!std::filesystem::exists(status) || errno == 0 || errno == ENOENT)
      throw InputError(Problem{path, "", "", "cannot be read (missing?)"});
    throw InputError(Problem{path, "", "", fmt::format("cannot be read: {}", std::strerror(errno))});
  }
  std::ostringstream text;
  text << f.rdbuf();
  if (f.bad()) throw InputError(Problem{path, "", "", "cannot be read: a read failed"});
  return text.str();
}

Csv read_csv(const std::string& path) {
  Csv csv;
  csv.path = path;
  std::istringstream in(read_whole_file(path));
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells = split(line);
    if (csv.header.empty()) {
      csv.header = std::move(cells);
      continue;
    }
    if (cells.size() != csv.header.size())
      throw InputError(Problem{fmt::format("{}, line {}", path, line_number), "", line,
                               fmt::format("{} fields, as in the header", csv.header.size())});
    csv.rows.push_back(std::move(cells));
  }
  if (csv.header.empty()) throw InputError(Problem{path, "", "", "is empty: a header line is needed"});
  return csv;
}

}  // namespace stigmergy
