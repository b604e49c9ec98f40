#pragma once
// A table of text cells printed as aligned text, Markdown or CSV: what
// `campaign plan`, `status`, `query` and `export` print.
#include <iosfwd>
#include <string>
#include <vector>

namespace campaign {

enum class TableFormat { kText, kMarkdown, kCsv };
TableFormat table_format(const std::string& name);  // "text", "md" or "csv"; throws otherwise

// Cells: "12.35" ("-" when not finite); "12.35 ± 0.40" (without the error when it is not finite).
std::string number_cell(double value, int digits);
std::string error_cell(double value, double std_error, int digits);

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  void print(std::ostream& out, TableFormat format) const;
};

}  // namespace campaign
