#include "core/input_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <system_error>
#include <utility>

#include "core/options.hpp"

namespace tb {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r' || s.front() == '\n'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r' || s.back() == '\n'))
    s.remove_suffix(1);
  return s;
}

void append_escaped(std::string& out, unsigned char c, bool keep_newline) {
  if (c == '\n' && keep_newline) {
    out += '\n';
  } else if (c == '\n') {
    out += "\\n";
  } else if (c == '\t') {
    out += "\\t";
  } else if (c == '\r') {
    out += "\\r";
  } else if (c < 0x20 || c == 0x7f) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    out += buf;
  } else {
    out += static_cast<char>(c);
  }
}

// Largest cut <= n that does not split a UTF-8 sequence.
std::size_t cut_point(std::string_view s, std::size_t n) {
  if (n >= s.size()) return s.size();
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return n;
}

template <class T>
NumberParse parse_whole(std::string_view text, T& out) {
  std::string_view s = trim(text);
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return NumberParse::not_a_number;  // "+-1"
  }
  if (s.empty()) return NumberParse::not_a_number;
  T v{};
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range && ptr == s.data() + s.size()) return NumberParse::out_of_range;
  if (ec != std::errc() || ptr != s.data() + s.size()) return NumberParse::not_a_number;
  out = v;
  return NumberParse::ok;
}

template <class T>
T parse_or_throw(std::string_view text, std::string_view what, const char* kind, const char* range) {
  T v{};
  switch (parse_number(text, v)) {
    case NumberParse::ok:
      return v;
    case NumberParse::out_of_range:
      throw InputError(std::string(what) + " = " + quote_input(text) + " is out of range; allowed: " + range);
    case NumberParse::not_a_number:
      break;
  }
  throw InputError(std::string(what) + " expects " + kind + ", got " + quote_input(text));
}

}  // namespace

std::string quote_input(std::string_view text, std::size_t max_chars) {
  const std::size_t n = cut_point(text, max_chars);
  std::string out = "'";
  for (std::size_t i = 0; i < n; ++i) append_escaped(out, static_cast<unsigned char>(text[i]), false);
  out += "'";
  if (n < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

std::string printable_message(std::string_view message, std::size_t max_bytes) {
  const std::size_t n = cut_point(message, max_bytes);
  std::string out;
  for (std::size_t i = 0; i < n; ++i) append_escaped(out, static_cast<unsigned char>(message[i]), true);
  if (n < message.size())
    out += "... (message cut at " + std::to_string(n) + " of " + std::to_string(message.size()) + " bytes)";
  return out;
}

NumberParse parse_number(std::string_view text, double& out) { return parse_whole(text, out); }
NumberParse parse_number(std::string_view text, int& out) { return parse_whole(text, out); }
NumberParse parse_number(std::string_view text, std::int64_t& out) { return parse_whole(text, out); }
NumberParse parse_number(std::string_view text, std::uint64_t& out) { return parse_whole(text, out); }

double parse_real_or_throw(std::string_view text, std::string_view what) {
  return parse_or_throw<double>(text, what, "a real number", "0 or a magnitude between 4.9e-324 and 1.8e308");
}

double parse_finite_or_throw(std::string_view text, std::string_view what) {
  const double v = parse_real_or_throw(text, what);
  if (!std::isfinite(v)) throw InputError(std::string(what) + " = " + quote_input(text) + " is not a finite number");
  return v;
}

std::uint64_t parse_uint64_or_throw(std::string_view text, std::string_view what) {
  return parse_or_throw<std::uint64_t>(text, what, "an integer in [0, 18446744073709551615]",
                                       "[0, 18446744073709551615] (0 to 2^64 - 1)");
}

std::int64_t parse_int64_or_throw(std::string_view text, std::string_view what) {
  return parse_or_throw<std::int64_t>(text, what, "an integer", "[-9223372036854775808, 9223372036854775807]");
}

double parse_duration_seconds(std::string_view text, std::string_view what) {
  const std::string bad = std::string(what) + " = " + quote_input(text) +
                          " is not a duration; allowed: a number > 0 of seconds, or followed by s, min or h "
                          "(e.g. 5400, 90min, 1.5h)";
  std::string_view number = text;
  double unit_s = 1.0;
  for (const auto& [suffix, seconds] : {std::pair<std::string_view, double>{"min", 60.0}, {"h", 3600.0}, {"s", 1.0}}) {
    if (number.size() > suffix.size() && number.substr(number.size() - suffix.size()) == suffix) {
      number.remove_suffix(suffix.size());
      unit_s = seconds;
      break;
    }
  }
  double v = 0.0;
  if (parse_number(number, v) != NumberParse::ok || !std::isfinite(v) || !(v > 0.0)) throw InputError(bad);
  return v * unit_s;
}

}  // namespace tb
