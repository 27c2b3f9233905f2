#pragma once
// Printing of responses: proto3 JSON (--json) or aligned human tables.
#include <google/protobuf/message.h>

#include <ostream>
#include <string>
#include <vector>

namespace spg::ctl {

/// proto3 JSON with the proto's own field names and default-valued fields included.
std::string to_json(const google::protobuf::Message& message);

/// A number with `digits` decimals; NaN and infinities as "-".
std::string num(double value, int digits = 3);

/// Columns aligned on their widest cell; numbers (cells starting with a digit, '-' or '+')
/// right-aligned, text left-aligned.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}
  void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  bool empty() const { return rows_.empty(); }
  void print(std::ostream& out) const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// "key: value" lines with the keys aligned.
class Fields {
 public:
  void add(const std::string& key, const std::string& value) { items_.emplace_back(key, value); }
  void print(std::ostream& out) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

}  // namespace spg::ctl
