#pragma once
// HTML text and tables for the study report: every text escaped, a table's cells with
// an optional class (the "~" cells), sort key, link and a second line (the paper's
// value); a sortable table's header sorts its rows (report_page.cpp's script).
#include <string>
#include <string_view>
#include <vector>

#include "report/table.hpp"

namespace campaign::html {

// &, <, >, " and ' as entities: any text from the database or a study file is safe in
// an element or a quoted attribute.
std::string escape(std::string_view text);

struct Cell {
  std::string text;
  std::string css_class;  // "" or, for example, "within-2se"
  std::string sort_key;   // data-value: what a numeric column sorts by ("" = by the text)
  std::string href;       // the text links here when set
  std::string note;       // a second line in small type (the paper's value)
};

struct HtmlTable {
  std::string id;       // "" for none
  std::string caption;  // "" for none
  std::vector<std::string> header;
  std::vector<bool> numeric;  // per column: sorts as numbers (cells' sort keys); others as text
  std::vector<std::vector<Cell>> rows;
  std::vector<std::string> row_keys;  // data-key of each row ("" = none): the run id of the runs table
  bool sortable = false;
};

// A text table's cells as they are (the same strings `campaign export` prints).
HtmlTable html_table(const Table& table, std::string id = "", std::string caption = "");

std::string render(const HtmlTable& table);

}  // namespace campaign::html
