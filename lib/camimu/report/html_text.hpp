// Text helpers of report.html's tables: HTML escaping, number formatting ("n/a" for non-finite),
// and the key/value table row. In namespace camimu::html, used by the html_* section files.
#pragma once
#include <Eigen/Core>
#include <fmt/core.h>
#include <optional>
#include <string>
#include <vector>

namespace camimu::html {

std::string esc(const std::string& s);  // & < > " ' as entities
// The number formatters take a fmt format string for one double ("{:.3f}"; fmt/format.h).
std::string fmt(double v, fmt::format_string<double> f = "{:.6g}");
std::string fmt3(const Eigen::Vector3d& v, fmt::format_string<double> f = "{:.6g}");  // "[x, y, z]"
std::string opt3(const std::optional<Eigen::Vector3d>& v,
                 fmt::format_string<double> f = "{:.6g}");                                  // or "not estimated"
std::string opt1(const std::optional<double>& v, fmt::format_string<double> f = "{:.6g}");  // or "n/a"
std::string code(const std::string& s);                                             // <code>escaped</code>
// One <tr> of a "kv" table: escaped name, value as given (HTML), escaped note.
void row(std::string& h, const std::string& name, const std::string& value_html, const std::string& note = "");
// The items as an escaped <ul> (with `ul_class` when not empty), or a "none" note when empty.
void list_or_none(std::string& h, const std::vector<std::string>& items, const std::string& ul_class = "");

}  // namespace camimu::html
