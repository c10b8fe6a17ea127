#include "core/io/text_scan.h"

#include <algorithm>

namespace fx::detail {

std::int64_t find_invalid_text_byte(std::string_view data) {
  const auto* s = reinterpret_cast<const unsigned char*>(data.data());
  const std::int64_t n = static_cast<std::int64_t>(data.size());
  std::int64_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c >= 0x20 && c < 0x7f) {
      ++i;
      continue;
    }
    if (c == '\n' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
      ++i;
      continue;
    }
    if (c < 0x80) return i;  // control character or DEL
    // Multi-byte UTF-8 sequence (RFC 3629): reject overlongs, surrogates and > U+10FFFF.
    int len;
    unsigned lo = 0x80, hi = 0xBF;
    if (c >= 0xC2 && c <= 0xDF)
      len = 2;
    else if (c == 0xE0)
      len = 3, lo = 0xA0;
    else if (c == 0xED)
      len = 3, hi = 0x9F;
    else if (c >= 0xE1 && c <= 0xEF)  // E0 and ED taken above
      len = 3;
    else if (c == 0xF0)
      len = 4, lo = 0x90;
    else if (c >= 0xF1 && c <= 0xF3)
      len = 4;
    else if (c == 0xF4)
      len = 4, hi = 0x8F;
    else
      return i;
    if (i + len > n) return i;
    if (s[i + 1] < lo || s[i + 1] > hi) return i;
    for (int k = 2; k < len; ++k)
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
    i += len;
  }
  return -1;
}

std::int64_t line_of_offset(std::string_view data, std::int64_t offset) {
  return 1 + std::count(data.begin(), data.begin() + std::min<std::int64_t>(offset, data.size()), '\n');
}

}  // namespace fx::detail
