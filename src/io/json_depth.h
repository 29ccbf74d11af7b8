// A guard the JSON readers (key file, glTF) run before nlohmann's parser, whose recursion a
// deeply nested document could exhaust.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace keyfit::io {

// The byte where nesting first goes deeper than `max_depth`, if it does: checked before the
// parser builds anything.
inline std::optional<std::size_t> too_deep(std::string_view text, int max_depth) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

}  // namespace keyfit::io
