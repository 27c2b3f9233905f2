#include "stream_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <limits>

#include "json.hpp"

namespace spg::telemetry_cli {

namespace {

int64_t now_ns(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const auto i = static_cast<size_t>(std::lround(q * static_cast<double>(sorted.size() - 1)));
  return sorted[i];
}

}  // namespace

double latency_ns(int64_t timestamp_ns, const char* clock, int64_t source_timestamp_ns) {
  if (timestamp_ns > 0 && std::strcmp(clock, "realtime") == 0) {
    return static_cast<double>(now_ns(CLOCK_REALTIME) - timestamp_ns);
  }
  if (timestamp_ns > 0 && std::strcmp(clock, "monotonic") == 0) {
    return static_cast<double>(now_ns(CLOCK_MONOTONIC) - timestamp_ns);
  }
  if (source_timestamp_ns > 0) {
    return static_cast<double>(now_ns(CLOCK_REALTIME) - source_timestamp_ns);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void StreamStats::add(const std::string& gripper_id, uint64_t sequence, double latency) {
  const auto now = Clock::now();
  if (received_ == 0) {
    first_ = now;
  }
  last_ = now;
  ++received_;
  auto it = last_sequence_.find(gripper_id);
  if (it == last_sequence_.end()) {
    last_sequence_.emplace(gripper_id, sequence);
  } else {
    if (sequence > it->second + 1) {
      ++gaps_;
      missing_ += sequence - it->second - 1;
    } else if (sequence <= it->second) {
      ++reordered_;
    }
    it->second = std::max(it->second, sequence);
  }
  if (!std::isnan(latency)) {
    latency_ns_.push_back(latency);
  }
}

std::string StreamStats::summary(bool json) const {
  std::vector<double> sorted = latency_ns_;
  std::sort(sorted.begin(), sorted.end());
  double mean = std::numeric_limits<double>::quiet_NaN();
  if (!sorted.empty()) {
    double sum = 0.0;
    for (const double v : sorted) {
      sum += v;
    }
    mean = sum / static_cast<double>(sorted.size());
  }
  const double span_s = std::chrono::duration<double>(last_ - first_).count();
  const double rate = received_ >= 2 && span_s > 0.0 ? static_cast<double>(received_ - 1) / span_s
                                                     : std::numeric_limits<double>::quiet_NaN();
  const double us = 1e-3;
  const double mn = sorted.empty() ? mean : sorted.front();
  const double mx = sorted.empty() ? mean : sorted.back();
  if (json) {
    const std::string latency = JsonObject()
                                    .uinteger("count", sorted.size())
                                    .num("min", mn * us)
                                    .num("mean", mean * us)
                                    .num("p50", percentile(sorted, 0.5) * us)
                                    .num("p99", percentile(sorted, 0.99) * us)
                                    .num("max", mx * us)
                                    .done();
    return JsonObject()
        .str("topic", "stats")
        .str("stream", topic_.c_str())
        .uinteger("received", received_)
        .num("span_s", span_s)
        .num("rate_hz", rate)
        .uinteger("instances", last_sequence_.size())
        .uinteger("sequence_gaps", gaps_)
        .uinteger("missing", missing_)
        .uinteger("reordered", reordered_)
        .raw("latency_us", latency)
        .done();
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "stats %s: received %llu in %.3f s (%.1f Hz), %zu gripper(s), sequence gaps %llu "
                "(%llu missing, %llu reordered), latency us min %.1f mean %.1f p50 %.1f p99 %.1f "
                "max %.1f",
                topic_.c_str(), static_cast<unsigned long long>(received_), span_s, rate,
                last_sequence_.size(), static_cast<unsigned long long>(gaps_),
                static_cast<unsigned long long>(missing_),
                static_cast<unsigned long long>(reordered_), mn * us, mean * us,
                percentile(sorted, 0.5) * us, percentile(sorted, 0.99) * us, mx * us);
  return buf;
}

}  // namespace spg::telemetry_cli
