#pragma once
// Private helpers for the small text formats of core (CSV tables, the model format).
#include <string>
#include <string_view>
#include <vector>

namespace spg::detail {

struct TextLine {
  int number = 0;    ///< 1-based line number in the input
  std::string text;  ///< trimmed, never empty, never a '#' comment
};

/// A content line as a view into the caller's text (no copy; valid while the text is).
struct TextLineView {
  int number = 0;         ///< 1-based line number in the input
  std::string_view text;  ///< trimmed, never empty, never a '#' comment
};

/// Limits every text format of core applies (documented next to each format).
constexpr std::size_t kMaxTextBytes = 1 << 20;
constexpr std::size_t kMaxLineChars = 4096;

/// Non-empty, non-comment lines, trimmed (CR tolerated). Throws InvalidArgument("TOO_LARGE") when
/// the text is over kMaxTextBytes ("<what> is larger than ...") or a line (comments included) is
/// over kMaxLineChars.
std::vector<TextLine> content_lines(const std::string& text, const std::string& what,
                                    std::size_t max_bytes = kMaxTextBytes);
/// The same lines and checks as content_lines, as views into `text`.
std::vector<TextLineView> content_line_views(std::string_view text, const std::string& what,
                                             std::size_t max_bytes = kMaxTextBytes);
/// Throws InvalidArgument("TOO_LARGE", "<what> has more than <max> <unit>") when count > max.
void check_count(std::size_t count, std::size_t max, const std::string& what,
                 const std::string& unit);
/// Splits on ',' and trims each field.
std::vector<std::string> split_fields(const std::string& line);
/// The same fields as views into `line`, into `out` (cleared first; its capacity is reused).
void split_field_views(std::string_view line, std::vector<std::string_view>& out);
/// Parses a finite double (locale independent). Throws InvalidArgument ("PARSE_ERROR" or
/// "NON_FINITE") naming `what` and the line number.
double parse_number(std::string_view field, int line_number, const std::string& what);
/// Shortest text that parses back to exactly the same double.
std::string format_number(double value);
/// Human text for messages: 6 significant digits.
std::string format_brief(double value);

}  // namespace spg::detail
