#include "text_util.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <system_error>

#include "spg/core/error.hpp"

namespace spg::detail {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) {
    return {};
  }
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

}  // namespace

std::vector<TextLineView> content_line_views(std::string_view text, const std::string& what,
                                             std::size_t max_bytes) {
  if (text.size() > max_bytes) {
    throw InvalidArgument("TOO_LARGE",
                          what + " is larger than " + std::to_string(max_bytes) + " bytes");
  }
  std::vector<TextLineView> out;
  int number = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const auto end = text.find('\n', pos);
    const std::string_view raw =
        text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    ++number;
    if (raw.size() > kMaxLineChars) {
      throw InvalidArgument("TOO_LARGE", "line " + std::to_string(number) + ": longer than " +
                                             std::to_string(kMaxLineChars) + " characters");
    }
    const std::string_view line = trim(raw);
    if (!line.empty() && line[0] != '#') {
      out.push_back({number, line});
    }
    if (end == std::string_view::npos) {
      break;
    }
    pos = end + 1;
  }
  return out;
}

std::vector<TextLine> content_lines(const std::string& text, const std::string& what,
                                    std::size_t max_bytes) {
  const auto views = content_line_views(text, what, max_bytes);
  std::vector<TextLine> out;
  out.reserve(views.size());
  for (const auto& v : views) {
    out.push_back({v.number, std::string(v.text)});
  }
  return out;
}

void check_count(std::size_t count, std::size_t max, const std::string& what,
                 const std::string& unit) {
  if (count > max) {
    throw InvalidArgument("TOO_LARGE", what + " has more than " + std::to_string(max) + " " + unit);
  }
}

void split_field_views(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t pos = 0;
  while (true) {
    const auto comma = line.find(',', pos);
    out.push_back(trim(
        line.substr(pos, comma == std::string_view::npos ? std::string_view::npos : comma - pos)));
    if (comma == std::string_view::npos) {
      break;
    }
    pos = comma + 1;
  }
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string_view> views;
  split_field_views(line, views);
  return {views.begin(), views.end()};
}

double parse_number(std::string_view field, int line_number, const std::string& what) {
  const auto not_a_number = [&] {
    return InvalidArgument("PARSE_ERROR", "line " + std::to_string(line_number) + ": " + what +
                                              " is not a number: '" + std::string(field) + "'");
  };
  if (field.empty()) {
    throw not_a_number();
  }
  double value = 0.0;
  const char* begin = field.data();
  const char* end = field.data() + field.size();
  if (field[0] == '+') {
    ++begin;
  }
  const auto res = std::from_chars(begin, end, value);
  if (res.ec != std::errc() || res.ptr != end) {
    throw not_a_number();
  }
  if (!std::isfinite(value)) {
    throw InvalidArgument("NON_FINITE", "line " + std::to_string(line_number) + ": " + what +
                                            " is not finite: '" + std::string(field) + "'");
  }
  return value;
}

std::string format_number(double value) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

std::string format_brief(double value) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", value);
  return buf;
}

}  // namespace spg::detail
