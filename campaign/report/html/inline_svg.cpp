#include "report/html/inline_svg.hpp"

#include <set>
#include <stdexcept>

#include "report/html/html_table.hpp"

namespace campaign::html {

namespace {

bool is_quote(char c) { return c == '"' || c == '\''; }

// Every value of an id="..." or id='...' attribute.
std::set<std::string, std::less<>> ids_of(std::string_view svg) {
  std::set<std::string, std::less<>> ids;
  for (std::size_t at = svg.find("id="); at != std::string_view::npos; at = svg.find("id=", at + 3)) {
    const bool attribute_start = at > 0 && (svg[at - 1] == ' ' || svg[at - 1] == '\t' || svg[at - 1] == '\n');
    if (!attribute_start || at + 3 >= svg.size() || !is_quote(svg[at + 3])) continue;
    const std::size_t end = svg.find(svg[at + 3], at + 4);
    if (end != std::string_view::npos) ids.emplace(svg.substr(at + 4, end - at - 4));
  }
  return ids;
}

// gnuplot opens and closes a group for every style it might use: the empty ones (without
// an id that something could refer to) draw nothing and are a third of a small figure.
std::string without_empty_groups(std::string_view svg) {
  std::string out;
  out.reserve(svg.size());
  std::size_t from = 0;
  for (std::size_t at = svg.find("<g "); at != std::string_view::npos; at = svg.find("<g ", at + 1)) {
    const std::size_t tag_end = svg.find('>', at);
    if (tag_end == std::string_view::npos) break;
    const std::size_t next = svg.find_first_not_of(" \t\r\n", tag_end + 1);
    const std::string_view tag = svg.substr(at, tag_end - at);
    if (next == std::string_view::npos || svg.compare(next, 4, "</g>") != 0 || tag.find(" id=") != std::string_view::npos)
      continue;
    out.append(svg.substr(from, at - from));
    from = next + 4;
    if (from < svg.size() && svg[from] == '\n') ++from;
    at = from - 1;
  }
  out.append(svg.substr(std::min(from, svg.size())));
  return out;
}

}  // namespace

std::string inline_svg(std::string_view svg, std::string_view id_prefix, std::string_view title) {
  const std::size_t start = svg.find("<svg");
  const std::size_t close = svg.rfind("</svg>");
  if (start == std::string_view::npos || close == std::string_view::npos || close < start)
    throw std::runtime_error("not an SVG image (no <svg> element)");
  const std::string compact = without_empty_groups(svg.substr(start, close + 6 - start));
  svg = compact;
  const auto ids = ids_of(svg);
  std::string out;
  out.reserve(svg.size() + 64 * ids.size());
  for (std::size_t k = 0; k < svg.size(); ++k) {
    const char c = svg[k];
    // an id's definition: id="name" -> id="<prefix>name"
    if (c == 'i' && svg.compare(k, 3, "id=") == 0 && k > 0 && (svg[k - 1] == ' ' || svg[k - 1] == '\t' ||
        svg[k - 1] == '\n') && k + 3 < svg.size() && is_quote(svg[k + 3])) {
      out.append(svg.substr(k, 4)).append(id_prefix);
      k += 3;
      continue;
    }
    // a reference: '#name' or "#name" (href) or (#name) (url)
    if (c == '#' && k > 0 && (is_quote(svg[k - 1]) || svg[k - 1] == '(')) {
      const std::size_t end = svg.find_first_of("\"')", k + 1);
      if (end != std::string_view::npos && ids.count(svg.substr(k + 1, end - k - 1))) {
        out.push_back('#');
        out.append(id_prefix);
        continue;
      }
    }
    out.push_back(c);
  }
  // gnuplot's <title>Gnuplot</title> is what a pointer over the figure shows
  const std::size_t title_at = out.find("<title>");
  const std::size_t title_end = title_at == std::string::npos ? title_at : out.find("</title>", title_at);
  if (title_end != std::string::npos) out.replace(title_at + 7, title_end - title_at - 7, escape(title));
  return out;
}

}  // namespace campaign::html
