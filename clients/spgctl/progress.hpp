#pragma once
// Progress of a streamed operation on stderr: a bar redrawn in place on a terminal, one plain line
// per step otherwise (`--progress auto|bar|lines|none`; auto: bar on a TTY, lines otherwise, none
// with --json, whose stderr carries only a JSON error).
#include <ostream>
#include <string>

#include "spg/v1/progress.pb.h"

namespace spg::ctl {

enum class ProgressMode { kNone, kLines, kBar };

/// The mode for a --progress value ("auto" resolved with `stderr_is_tty` and `json`); throws
/// std::invalid_argument for an unknown value.
ProgressMode progress_mode(const std::string& value, bool stderr_is_tty, bool json);

/// "[########............]  4/11" for step 4 of 11 in `width` cells.
std::string progress_bar(unsigned step, unsigned steps, int width = 24);

/// One plain line: "SenseStiffness op-3 step 4/11 measured 30.0 kPa deflection 0.512 mm
/// force 0.210 N" (deflection and force only when known).
std::string progress_line(const v1::OperationProgress& p);

class ProgressView {
 public:
  ProgressView(std::ostream& err, ProgressMode mode) : err_(err), mode_(mode) {}
  ~ProgressView() { finish(); }
  ProgressView(const ProgressView&) = delete;
  ProgressView& operator=(const ProgressView&) = delete;

  void show(const v1::OperationProgress& p);
  /// Ends the bar's line (once).
  void finish();

 private:
  std::ostream& err_;
  ProgressMode mode_;
  bool drawn_ = false;
};

}  // namespace spg::ctl
