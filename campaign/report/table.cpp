#include "report/table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace campaign {

namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

TableFormat table_format(const std::string& name) {
  if (name == "text") return TableFormat::kText;
  if (name == "md") return TableFormat::kMarkdown;
  if (name == "csv") return TableFormat::kCsv;
  throw std::invalid_argument("unknown format '" + name + "' (expected text, md or csv)");
}

std::string number_cell(double value, int digits) {
  return std::isfinite(value) ? fmt::format("{:.{}f}", value, digits) : "-";
}

std::string error_cell(double value, double std_error, int digits) {
  if (!std::isfinite(value)) return "-";
  return std::isfinite(std_error) ? fmt::format("{:.{}f} ± {:.{}f}", value, digits, std_error, digits)
                                  : number_cell(value, digits);
}

void Table::print(std::ostream& out, TableFormat format) const {
  if (format == TableFormat::kCsv) {
    const auto line = [&out](const std::vector<std::string>& cells) {
      for (size_t c = 0; c < cells.size(); ++c) out << (c ? "," : "") << csv_cell(cells[c]);
      out << "\n";
    };
    line(header);
    for (const auto& row : rows) line(row);
    return;
  }
  std::vector<size_t> width(header.size(), 0);
  for (size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& row : rows)
    for (size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], row[c].size());
  const bool md = format == TableFormat::kMarkdown;
  const auto line = [&](const std::vector<std::string>& cells) {
    if (md) out << "|";
    for (size_t c = 0; c < width.size(); ++c) {
      const std::string& cell = c < cells.size() ? cells[c] : std::string();
      out << (md ? " " : c ? "  " : "") << cell << std::string(width[c] - cell.size(), ' ') << (md ? " |" : "");
    }
    out << "\n";
  };
  line(header);
  if (md) {
    out << "|";
    for (size_t w : width) out << std::string(w + 2, '-') << "|";
    out << "\n";
  }
  for (const auto& row : rows) line(row);
}

}  // namespace campaign
