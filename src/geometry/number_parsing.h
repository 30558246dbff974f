#pragma once
// Numbers in text files, read one way by every reader: the whole token, decimal only (no hex
// floats, no leading blanks), correctly rounded with std::from_chars, so a %.17g or shortest
// write reads back bit-exact and a value means the same in a mesh, a constraints or a .def file.
// Thread-safety: reentrant.
#include <cstdint>
#include <string>
#include <string_view>

namespace arapedit {

enum class NumberStatus { ok, not_a_number, not_finite };

/// Parses the whole token as a double. A leading '+' is accepted; a value too small for a
/// double reads as the nearest one (down to zero). NaN, Inf and overflow give not_finite.
NumberStatus parse_double(std::string_view token, double& out);

/// Parses the whole token as a decimal integer (leading '+' accepted).
bool parse_int(std::string_view token, std::int64_t& out);

/// Why parse_int refused `token`, for a message after the token: "is not an integer", or
/// "is an integer too large for any index" for one past 64 bits.
std::string integer_refusal(std::string_view token);

/// A token as error messages quote it: non-printable and non-ASCII bytes become \xNN (so a NUL
/// cannot cut the message short, nor broken UTF-8 garble the terminal), long tokens are cut at
/// 40 bytes.
std::string printable(std::string_view token);

/// printable(token) in single quotes: 'token'.
std::string quoted_token(std::string_view token);

/// A count as messages say it: "1 group", "2 groups".
std::string count_text(long long n, const char* one, const char* many);

/// The shortest text that reads back as exactly v ("1.0000001e+12", not %g's "1e+12"): for
/// messages that say a value is out of range, which a rounded value would seem not to be.
std::string exact_number_text(double v);

/// A number as messages quote it: printf's %g with `significant_digits` (17: the exact value).
std::string number_text(double v, int significant_digits = 6);

}  // namespace arapedit
