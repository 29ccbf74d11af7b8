// Base64 (RFC 4648, with padding) of bytes and of number arrays, for data embedded in text
// formats (the HTML report).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace keyfit::io {

std::string base64(std::string_view bytes);
// The bytes of standard or URL-safe base64, padding optional (glTF's data: URIs); unset for a
// character of neither alphabet.
std::optional<std::string> base64_decode(std::string_view text);

// The numbers as little-endian IEEE floats (float32 rounds each value), then base64.
std::string base64_float32(std::span<const double> values);
std::string base64_float64(std::span<const double> values);

}  // namespace keyfit::io
