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

std::string number_text(double v, int significant_digits) {
  char text[40];
  std::snprintf(text, sizeof text, "%.*g", significant_digits, v);
  return text;
}

}  // namespace arapedit
