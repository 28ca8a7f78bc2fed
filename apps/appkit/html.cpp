#include "appkit/html.h"

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace mixlab::apps {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string html_table(const std::vector<std::string>& header,
                       const std::vector<std::vector<std::string>>& rows) {
  std::string out = "<table>\n<thead><tr>";
  for (const auto& h : header) out += "<th>" + html_escape(h) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    out += "<tr>";
    for (const auto& cell : row) out += "<td>" + html_escape(cell) + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

std::string inline_svg(const std::filesystem::path& svg_file) {
  std::ifstream in(svg_file);
  if (!in) throw std::runtime_error(svg_file.string() + ": cannot read figure");
  std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto start = svg.find("<svg");
  if (start == std::string::npos) throw std::runtime_error(svg_file.string() + ": not an SVG file");
  return "<div class=\"figure\">" + svg.substr(start) + "</div>\n";
}

std::string html_page(const std::string& title, const std::string& body) {
  return "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         html_escape(title) +
         "</title>\n<style>\n"
         "body{font-family:Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 "
         "1em;color:#222;line-height:1.45}\n"
         "h1{font-size:1.7em;border-bottom:2px solid "
         "#444;padding-bottom:.2em}h2{margin-top:1.8em;border-bottom:1px solid #bbb}\n"
         "table{border-collapse:collapse;margin:.8em 0;font-size:.9em}th,td{border:1px solid "
         "#ccc;padding:.25em .6em;text-align:right}\n"
         "th{background:#f0f0f0}td:first-child,th:first-child{text-align:left}\n"
         ".figure "
         "svg{max-width:100%;height:auto}.figures{display:flex;flex-wrap:wrap;gap:1em}.figures "
         ".figure{flex:1 1 480px}\n"
         ".note{background:#f7f7e8;border-left:4px solid #c8b400;padding:.5em "
         "1em}code{background:#f3f3f3;padding:0 .2em}\n"
         "</style>\n</head>\n<body>\n" +
         body + "\n</body>\n</html>\n";
}

}  // namespace mixlab::apps
