#pragma once
// A table of text cells printed as aligned text, Markdown or CSV: what
// `campaign plan`, `status`, `query` and `export` print.
#include <iosfwd>
#include <string>
#include <vector>

namespace campaign {

enum class TableFormat { kText, kMarkdown, kCsv };
TableFormat table_format(const std::string& name);  // "text", "md" or "csv"; throws otherwise

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  void print(std::ostream& out, TableFormat format) const;
};

}  // namespace campaign
