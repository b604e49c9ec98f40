#include "report/html/html_table.hpp"

#include <fmt/format.h>

namespace campaign::html {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

HtmlTable html_table(const Table& table, std::string id, std::string caption) {
  HtmlTable t;
  t.id = std::move(id);
  t.caption = std::move(caption);
  t.header = table.header;
  for (const auto& row : table.rows) {
    std::vector<Cell> cells;
    for (const std::string& text : row) cells.push_back({text, "", "", "", ""});
    t.rows.push_back(std::move(cells));
  }
  return t;
}

namespace {

std::string attribute(std::string_view name, std::string_view value) {
  return value.empty() ? std::string() : fmt::format(" {}=\"{}\"", name, escape(value));
}

std::string cell_html(const Cell& c) {
  std::string inner = c.href.empty() ? escape(c.text)
                                     : fmt::format("<a href=\"{}\">{}</a>", escape(c.href), escape(c.text));
  if (!c.note.empty()) inner += fmt::format("<br><small class=\"paper\">{}</small>", escape(c.note));
  return fmt::format("<td{}{}>{}</td>", attribute("class", c.css_class), attribute("data-value", c.sort_key), inner);
}

}  // namespace

std::string render(const HtmlTable& t) {
  std::string out = fmt::format("<table class=\"data{}\"{}>\n", t.sortable ? " sortable" : "", attribute("id", t.id));
  if (!t.caption.empty()) out += fmt::format("<caption>{}</caption>\n", escape(t.caption));
  out += "<thead><tr>";
  for (std::size_t c = 0; c < t.header.size(); ++c) {
    const bool numeric = c < t.numeric.size() && t.numeric[c];
    out += fmt::format("<th scope=\"col\"{}{}>{}</th>", t.sortable ? attribute("data-sort", numeric ? "num" : "text") : "",
                       t.sortable ? " title=\"click to sort\"" : "", escape(t.header[c]));
  }
  out += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    out += fmt::format("<tr{}>", attribute("data-key", r < t.row_keys.size() ? t.row_keys[r] : ""));
    for (const Cell& c : t.rows[r]) out += cell_html(c);
    out += "</tr>\n";
  }
  return out + "</tbody></table>\n";
}

}  // namespace campaign::html
