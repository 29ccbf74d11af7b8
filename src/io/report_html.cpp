#include "keyfit/io/report_html.h"

#include <fmt/format.h>

#include <string_view>

#include "io/report_data.h"
#include "keyfit_report_css.h"
#include "keyfit_report_html.h"
#include "keyfit_report_js.h"

namespace keyfit::report_html {
namespace {

std::string joined(std::span<const std::string_view> pieces) {
  std::string text;
  for (std::string_view piece : pieces) text += piece;
  return text;
}

std::string html_escaped(std::string_view text) {
  std::string escaped;
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

// JSON that can sit inside a <script> element: '<' only occurs inside JSON strings, where
// \u003c means the same, so neither "</script>" nor "<!--" can appear in the element.
std::string script_safe(std::string_view json) {
  std::string safe;
  safe.reserve(json.size());
  for (char c : json) {
    if (c == '<') {
      safe += "\\u003c";
    } else {
      safe += c;
    }
  }
  return safe;
}

// The page with each {{name}} of the template replaced by its value, in one pass over the
// template, so that a value holding "{{...}}" is never substituted again.
std::string filled(std::string_view page,
                   std::span<const std::pair<std::string_view, std::string>> values) {
  std::string text;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = page.find("{{", at);
    if (open == std::string_view::npos) break;
    const std::size_t close = page.find("}}", open);
    if (close == std::string_view::npos) break;
    const std::string_view name = page.substr(open + 2, close - open - 2);
    text += page.substr(at, open - at);
    bool known = false;
    for (const auto& [key, value] : values) {
      if (key == name) {
        text += value;
        known = true;
      }
    }
    if (!known) text += page.substr(open, close + 2 - open);
    at = close + 2;
  }
  text += page.substr(at);
  return text;
}

}  // namespace

Result<std::string> format(const Reduction& reduction, const ReportInput& input) {
  const Clip& clip = reduction.target;
  if (reduction.keyed.channels.size() != static_cast<std::size_t>(clip.channel_count()) ||
      reduction.channels.size() != static_cast<std::size_t>(clip.channel_count())) {
    return Error{fmt::format(
        "{}: the report needs the Euler keys of every channel (KeyForms::euler)", input.name)};
  }
  const std::string page = joined(kReportPage);
  const std::pair<std::string_view, std::string> values[] = {
      {"title", html_escaped(fmt::format("keyfit report: {}", input.name))},
      {"style", joined(kReportStyle)},
      {"data",
       script_safe(report_data(reduction, input)
                       .dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace))},
      {"script", joined(kReportScript)}};
  return filled(page, values);
}

}  // namespace keyfit::report_html
