// The one classification of failures into canonical codes (error.hpp).
#include "spg/core/error.hpp"

#include <new>

namespace spg {

const char* code_name(Code code) noexcept {
  switch (code) {
    case Code::kOk:
      return "OK";
    case Code::kCancelled:
      return "CANCELLED";
    case Code::kInvalidArgument:
      return "INVALID_ARGUMENT";
    case Code::kDeadlineExceeded:
      return "DEADLINE_EXCEEDED";
    case Code::kNotFound:
      return "NOT_FOUND";
    case Code::kFailedPrecondition:
      return "FAILED_PRECONDITION";
    case Code::kAborted:
      return "ABORTED";
    case Code::kOutOfRange:
      return "OUT_OF_RANGE";
    case Code::kInternal:
      return "INTERNAL";
    case Code::kUnavailable:
      return "UNAVAILABLE";
    case Code::kResourceExhausted:
      return "RESOURCE_EXHAUSTED";
    case Code::kPermissionDenied:
      return "PERMISSION_DENIED";
    case Code::kUnauthenticated:
      return "UNAUTHENTICATED";
  }
  return "UNKNOWN";
}

std::string bounded_text(const std::string& text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  static constexpr char kMark[] = "...";
  const std::size_t room = max_bytes > 3 ? max_bytes - 3 : 0;
  std::size_t cut = room;
  // Step back over UTF-8 continuation bytes so that no sequence is split.
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0U) == 0x80U) --cut;
  return text.substr(0, cut) + kMark;
}

namespace {

Code code_of(const Error& e, bool deadline) {
  if (dynamic_cast<const InvalidArgument*>(&e)) return Code::kInvalidArgument;
  if (dynamic_cast<const OutOfRange*>(&e)) return Code::kOutOfRange;
  if (dynamic_cast<const NotFound*>(&e)) return Code::kNotFound;
  if (dynamic_cast<const FailedPrecondition*>(&e)) return Code::kFailedPrecondition;
  if (dynamic_cast<const Aborted*>(&e)) return Code::kAborted;
  if (dynamic_cast<const Unavailable*>(&e)) return Code::kUnavailable;
  if (dynamic_cast<const Unauthenticated*>(&e)) return Code::kUnauthenticated;
  if (dynamic_cast<const PermissionDenied*>(&e)) return Code::kPermissionDenied;
  if (dynamic_cast<const Cancelled*>(&e))
    return deadline ? Code::kDeadlineExceeded : Code::kCancelled;
  return Code::kInternal;
}

ErrorReport make(Code code, const std::string& reason, const std::string& text) {
  ErrorReport r;
  r.code = code;
  r.reason = bounded_text(reason, kMaxErrorTokenBytes);
  r.message = bounded_text("[" + r.reason + "] " + text, kMaxErrorMessageBytes);
  return r;
}

}  // namespace

ErrorReport describe_error(const std::exception_ptr& error, bool deadline) noexcept {
  try {
    try {
      std::rethrow_exception(error);
    } catch (const Error& e) {
      ErrorReport r = make(code_of(e, deadline), e.reason(), e.what());
      if (const auto* f = dynamic_cast<const FieldTag*>(&e))
        r.field = bounded_text(f->field(), kMaxErrorTokenBytes);
      if (const auto* o = dynamic_cast<const OutOfRange*>(&e)) {
        r.has_range = true;
        r.lo = o->lo();
        r.hi = o->hi();
      }
      if (const auto* m = dynamic_cast<const MotionInProgress*>(&e)) {
        r.running_operation = m->operation();
        r.running_operation_id = m->operation_id();
      }
      return r;
    } catch (const std::bad_alloc&) {
      return make(Code::kResourceExhausted, "OUT_OF_MEMORY", "out of memory");
    } catch (const std::exception& e) {
      return make(Code::kInternal, "INTERNAL", e.what());
    } catch (...) {
      return make(Code::kInternal, "INTERNAL", "unknown exception");
    }
  } catch (...) {
    ErrorReport r;  // building the report itself failed (allocation)
    return r;
  }
}

}  // namespace spg
