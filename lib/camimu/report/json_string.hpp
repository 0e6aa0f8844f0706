// A JSON string literal (RFC 8259), the one escaper of the JSON export and the report's data.
#pragma once
#include <string>
#include <string_view>

namespace camimu {

// Appends "s" quoted and escaped. html_safe also escapes < > & as \u003c \u003e \u0026, so the
// text can sit inside an HTML <script> element.
void append_json_string(std::string& out, std::string_view s, bool html_safe = false);

}  // namespace camimu
