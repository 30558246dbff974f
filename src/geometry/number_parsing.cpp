#include "geometry/number_parsing.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace arapedit {

NumberStatus parse_double(std::string_view token, double& out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  if (b == e || *b == '+' || (b != token.data() && *b == '-')) return NumberStatus::not_a_number;
  auto r = std::from_chars(b, e, out);
  if (r.ec == std::errc::result_out_of_range) {
    // from_chars reports both overflow and underflow here; underflow is a legitimate tiny value.
    double probe = 0;
    std::string copy(b, e);
    probe = std::strtod(copy.c_str(), nullptr);
    if (std::isfinite(probe) && r.ptr == e) {
      out = probe;
      return NumberStatus::ok;
    }
    return r.ptr == e ? NumberStatus::not_finite : NumberStatus::not_a_number;
  }
  if (r.ec != std::errc() || r.ptr != e) return NumberStatus::not_a_number;
  if (!std::isfinite(out)) return NumberStatus::not_finite;
  return NumberStatus::ok;
}

bool parse_int(std::string_view token, std::int64_t& out) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  if (b == e || *b == '+' || (b != token.data() && *b == '-')) return false;
  auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

std::string integer_refusal(std::string_view token) {
  std::string_view digits = token;
  if (!digits.empty() && (digits.front() == '+' || digits.front() == '-')) digits.remove_prefix(1);
  const bool whole = !digits.empty() && digits.find_first_not_of("0123456789") == std::string_view::npos;
  return whole ? "is an integer too large for any index" : "is not an integer";
}

std::string printable(std::string_view token) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  std::size_t limit = token.size() > 40 ? 40 : token.size();
  for (std::size_t i = 0; i < limit; ++i) {
    auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > limit) out += "...";
  return out;
}

std::string quoted_token(std::string_view token) {
  std::string out = "'";  // by append: GCC 12 warns falsely (-Wrestrict) on "'" + std::string
  out.append(printable(token)).append("'");
  return out;
}

std::string count_text(long long n, const char* one, const char* many) {
  std::string out = std::to_string(n);
  out.append(" ").append(n == 1 ? one : many);
  return out;
}

std::string exact_number_text(double v) {
  char text[40];
  const auto end = std::to_chars(text, text + sizeof text, v).ptr;
  return std::string(text, end);
}

std::string number_text(double v, int significant_digits) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", significant_digits, v);
  return text;
}

}  // namespace arapedit
