// facexfer — internal helpers for the text parsers (OBJ, ASCII PLY). Not a public header.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

namespace fx::detail {

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f' || c == '\r'; }

inline const char* skip_blanks(const char* p, const char* end) {
  while (p < end && is_blank(*p)) ++p;
  return p;
}

inline const char* skip_token(const char* p, const char* end) {
  while (p < end && !is_blank(*p)) ++p;
  return p;
}

//! Parses one floating-point number at p (after optional blanks). Returns the end of the number
//! or nullptr when there is none. Accepts a leading '+' (some exporters write it).
inline const char* parse_double(const char* p, const char* end, double& out) {
  p = skip_blanks(p, end);
  if (p < end && *p == '+') ++p;
  auto [q, ec] = std::from_chars(p, end, out);
  if (ec == std::errc::result_out_of_range) {
    // from_chars leaves `out` untouched on overflow/underflow: treat as non-finite/zero.
    out = (*p == '-') ? -HUGE_VAL : HUGE_VAL;
    return q;
  }
  if (ec != std::errc() || q == p) return nullptr;
  return q;
}

//! Parses a signed integer of at most 18 digits. Returns end or nullptr.
inline const char* parse_int64(const char* p, const char* end, std::int64_t& out) {
  bool negative = false;
  if (p < end && (*p == '-' || *p == '+')) negative = (*p++ == '-');
  const char* start = p;
  std::int64_t v = 0;
  while (p < end && *p >= '0' && *p <= '9') {
    if (p - start >= 18) return nullptr;
    v = v * 10 + (*p++ - '0');
  }
  if (p == start) return nullptr;
  out = negative ? -v : v;
  return p;
}

//! Finds the first byte that is not valid UTF-8 text (control characters other than tab,
//! newline, CR, VT, FF count as invalid: they mean binary data). Returns the offset or -1.
std::int64_t find_invalid_text_byte(std::string_view data);

//! 1-based line number of byte `offset` in `data`.
std::int64_t line_of_offset(std::string_view data, std::int64_t offset);

// A number to append in its shortest exact form (std::to_chars); far faster than iostreams.
template <class T>
struct Num {
  T value;
};
template <class T>
Num<T> num(T v) {
  return {v};
}

// A number to append with a fixed count of significant digits (shortest form within them).
struct Digits {
  double value;
  int digits;
};

//! A decimal with a fixed number of places, given as round(value · 10^places): written exactly,
//! trailing zeros dropped ("-12.5", "3", "0.0001").
struct FixedPoint {
  std::int64_t scaled;
  int places;
};

class TextOut {
public:
  explicit TextOut(std::size_t reserve) { s_.reserve(reserve); }
  TextOut& operator<<(std::string_view v) {
    s_.append(v);
    return *this;
  }
  TextOut& operator<<(char c) {
    s_.push_back(c);
    return *this;
  }
  template <class T>
  TextOut& operator<<(Num<T> n) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, n.value);
    s_.append(buf, r.ptr);
    return *this;
  }
  TextOut& operator<<(Digits n) {
    char buf[48];
    auto r = std::to_chars(buf, buf + sizeof buf, n.value, std::chars_format::general, n.digits);
    s_.append(buf, r.ptr);
    return *this;
  }
  TextOut& operator<<(FixedPoint n) {
    char buf[48];
    char* p = buf;
    std::uint64_t q = n.scaled < 0 ? 0 - static_cast<std::uint64_t>(n.scaled) : static_cast<std::uint64_t>(n.scaled);
    if (n.scaled < 0) *p++ = '-';
    std::uint64_t unit = 1;
    for (int i = 0; i < n.places; ++i) unit *= 10;
    p = std::to_chars(p, buf + sizeof buf, q / unit).ptr;
    std::uint64_t frac = q % unit;
    if (frac != 0) {
      int places = n.places;
      while (frac % 10 == 0) frac /= 10, --places;
      *p++ = '.';
      char* end = p + places;
      for (char* d = end; d-- > p;) *d = static_cast<char>('0' + frac % 10), frac /= 10;
      p = end;
    }
    s_.append(buf, p);
    return *this;
  }
  std::string take() { return std::move(s_); }

private:
  std::string s_;
};

}  // namespace fx::detail
