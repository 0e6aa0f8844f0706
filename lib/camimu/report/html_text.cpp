// HTML escaping and number formatting for report.html (html_text.hpp).
#include "camimu/report/html_text.hpp"

#include <cmath>

#include <fmt/format.h>

namespace camimu::html {

std::string esc(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string fmt(double v, fmt::format_string<double> f) {
  if (!std::isfinite(v)) return "n/a";
  return fmt::vformat(f, fmt::make_format_args(v));
}
std::string fmt3(const Eigen::Vector3d& v, fmt::format_string<double> f) {
  return "[" + fmt(v.x(), f) + ", " + fmt(v.y(), f) + ", " + fmt(v.z(), f) + "]";
}
std::string opt3(const std::optional<Eigen::Vector3d>& v, fmt::format_string<double> f) {
  return v ? fmt3(*v, f) : std::string("not estimated");
}
std::string opt1(const std::optional<double>& v, fmt::format_string<double> f) {
  return v ? fmt(*v, f) : std::string("n/a");
}

void row(std::string& h, const std::string& name, const std::string& value_html, const std::string& note) {
  h += "<tr><th>" + esc(name) + "</th><td>" + value_html + "</td><td class=\"note\">" + esc(note) + "</td></tr>\n";
}

std::string code(const std::string& s) { return "<code>" + esc(s) + "</code>"; }

void list_or_none(std::string& h, const std::vector<std::string>& items, const std::string& ul_class) {
  if (items.empty()) {
    h += "<p class=\"note\">none</p>";
    return;
  }
  h += ul_class.empty() ? "<ul>" : "<ul class=\"" + ul_class + "\">";
  for (const auto& x : items) h += "<li>" + esc(x) + "</li>";
  h += "</ul>";
}

}  // namespace camimu::html
