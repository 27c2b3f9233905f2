// The control lease on DDS (issue 12): a real spgd with leases enabled (timeout 4 s) publishes the
// lease on the v2 state topics; Cyclone's spg-telemetry, a Fast DDS subscriber of the native
// topic and a Fast DDS subscriber of the ROS 2 topic must all see it follow what the gRPC calls
// (spgctl) returned: AcquireLease -> that holder with that expiry, RetainLease -> the new expiry,
// ReturnLease -> no holder, a lease left alone -> no holder and `lease_expired` from its expiry on.
// The Fast DDS lines must equal Cyclone's for the same sample.
#include <gtest/gtest.h>
#include <time.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <thread>

#include "lines.hpp"

namespace spg::interop {
namespace {

constexpr long long kSecond = 1000000000LL;

/// "key": "value" in spgctl's indented JSON.
std::string pretty_str(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\": \"";
  const size_t at = text.find(k);
  if (at == std::string::npos) return {};
  return text.substr(at + k.size(), text.find('"', at + k.size()) - at - k.size());
}

/// RFC 3339 UTC ("2026-12-19T19:30:00.123Z", proto3 JSON's Timestamp) -> ns since the epoch.
long long rfc3339_ns(const std::string& s) {
  tm t{};
  int consumed = 0;
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%d%n", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour,
                  &t.tm_min, &t.tm_sec, &consumed) != 6)
    return -1;
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  long long ns = static_cast<long long>(timegm(&t)) * kSecond;
  if (s[static_cast<size_t>(consumed)] == '.') {
    long long scale = kSecond / 10;
    for (size_t i = static_cast<size_t>(consumed) + 1;
         i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])) != 0; ++i) {
      ns += (s[i] - '0') * scale;
      scale /= 10;
    }
  }
  return ns;
}

struct GrpcLease {
  std::string id, holder;
  long long expire_ns = -1, timeout_ms = -1;
};

class LeaseOnDds : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir();
    ASSERT_FALSE(dir_.empty());
    domain_ = 220 + static_cast<int>(getpid() % 12);
    id_ = std::string("spg-lease-") + std::to_string(getpid());
    std::printf("domain %d, gripper %s, scratch %s\n", domain_, id_.c_str(), dir_.c_str());
    write_text(dir_ + "/spgd.yaml",
               "listen: 127.0.0.1:0\ngripper_id: " + id_ +
                   "\nstorage:\n  path: \":memory:\"\n"
                   "driver:\n  kind: mock\n  object: medium\n  time_scale: 20\n"
                   "leases:\n  enabled: true\n  timeout_s: 4\n"
                   "telemetry:\n  enabled: true\n  domain_id: " +
                   std::to_string(domain_) + "\n  config: " + SPG_INTEROP_DDS_XML +
                   "\n  state_rate_hz: 100\n  ros2: true\n");
    spgd_ = std::make_unique<Child>(
        std::vector<std::string>{SPG_INTEROP_SPGD, "--config", dir_ + "/spgd.yaml",
                                 "--address-file", dir_ + "/addr"},
        dir_ + "/spgd.out", dir_ + "/spgd.err");
    ASSERT_TRUE(wait_until(
        [&] { return read_text(dir_ + "/addr").find('\n') != std::string::npos; }, spgd_.get(), 60))
        << read_text(dir_ + "/spgd.err");
    address_ = read_text(dir_ + "/addr");
    address_.pop_back();
  }

  /// `spgctl --json lease ARGS`; its stdout ("" on failure).
  std::string spgctl(const std::vector<std::string>& args, const std::string& name) {
    std::vector<std::string> argv{SPG_INTEROP_SPGCTL, "--address", address_, "--timeout", "20",
                                  "--json",           "lease"};
    argv.insert(argv.end(), args.begin(), args.end());
    Child c(argv, dir_ + "/" + name + ".out", dir_ + "/" + name + ".err");
    const int rc = c.wait(60);
    EXPECT_EQ(rc, 0) << name << ": " << read_text(dir_ + "/" + name + ".err");
    return rc == 0 ? read_text(dir_ + "/" + name + ".out") : std::string();
  }
  GrpcLease lease_call(const std::vector<std::string>& args, const std::string& name) {
    const std::string out = spgctl(args, name);
    GrpcLease l;
    l.id =
        pretty_str(out, "lease_id").empty() ? pretty_str(out, "id") : pretty_str(out, "lease_id");
    l.holder = pretty_str(out, "holder");
    l.expire_ns = rfc3339_ns(pretty_str(out, "expire_time"));
    const size_t at = out.find("\"timeout_ms\": ");
    if (at != std::string::npos) l.timeout_ms = std::atoll(out.c_str() + at + 14);
    std::printf("%s: holder '%s', expires %lld ns, timeout %lld ms\n", name.c_str(),
                l.holder.c_str(), l.expire_ns, l.timeout_ms);
    return l;
  }

  std::string dir_, id_, address_;
  int domain_ = 0;
  std::unique_ptr<Child> spgd_;
};

struct Sub {
  std::string name, out;
  std::unique_ptr<Child> child;
  size_t seen = 0;  ///< state lines already looked at (a phase starts after them)
};

TEST_F(LeaseOnDds, HolderAndExpiryFollowTheGrpcCalls) {
  std::vector<Sub> subs;
  const std::string dom = std::to_string(domain_);
  auto start = [&](const std::string& name, const std::vector<std::string>& argv) {
    Sub s{name, dir_ + "/" + name + ".out", nullptr, 0};
    s.child = std::make_unique<Child>(argv, s.out, dir_ + "/" + name + ".err");
    subs.push_back(std::move(s));
  };
  start("cyclone", {SPG_INTEROP_TELEMETRY, "--config", SPG_INTEROP_DDS_XML, "--domain", dom,
                    "--topic", "state", "--gripper-id", id_, "--json", "--duration", "240"});
  start("fastdds", {SPG_INTEROP_FASTDDS_SUB, "--domain", dom, "--timeout", "240"});
  start("fastdds-ros2", {SPG_INTEROP_FASTDDS_SUB, "--ros2", "--domain", dom, "--timeout", "240"});

  // Waits until every subscriber has a state line, after the ones of the previous phase, that
  // satisfies `pred`; returns those first lines (empty string where none came).
  auto phase = [&](const std::string& what, const std::function<bool(const std::string&)>& pred) {
    std::map<std::string, std::string> first;
    for (Sub& s : subs) {
      const bool ok = wait_until(
          [&] {
            const auto st = lines_of(s.out, "state", id_);
            for (size_t i = s.seen; i < st.size(); ++i) {
              if (pred(st[i])) {
                first[s.name] = st[i];
                s.seen = i + 1;
                return true;
              }
            }
            return false;
          },
          s.child.get(), 60);
      EXPECT_TRUE(ok) << s.name << ": no state line " << what << "\n"
                      << read_text(s.out).substr(0, 1500);
    }
    return first;
  };
  const auto held_by = [](const std::string& holder) {
    return [holder](const std::string& l) {
      return json_bool(l, "lease_held") == 1 && json_str(l, "lease_holder") == holder;
    };
  };
  const auto free_lease = [](const std::string& l) {
    return json_bool(l, "lease_enabled") == 1 && json_bool(l, "lease_held") == 0 &&
           json_str(l, "lease_holder").empty() && json_int(l, "lease_expire_time_ns") == 0;
  };

  // Nobody holds it yet.
  for (const auto& [name, l] : phase("with leases enabled and free", free_lease))
    EXPECT_EQ(json_bool(l, "lease_expired"), 0) << name << ": " << l;

  // AcquireLease: that holder, that expiry.
  const GrpcLease a = lease_call({"acquire"}, "acquire");
  ASSERT_FALSE(a.holder.empty());
  ASSERT_GT(a.expire_ns, 0);
  EXPECT_EQ(a.timeout_ms, 4000);
  for (const auto& [name, l] : phase("held by the acquirer", held_by(a.holder))) {
    const long long exp = json_int(l, "lease_expire_time_ns");
    // Both are the system clock plus the same remaining time: equal but for the milliseconds
    // GetState rounds to and the moments the two clocks were read.
    EXPECT_LT(std::llabs(exp - a.expire_ns), kSecond / 2) << name << ": " << l;
    EXPECT_GT(exp, json_int(l, "timestamp_ns")) << name;
    EXPECT_LE(exp - json_int(l, "timestamp_ns"), a.timeout_ms * 1000000LL) << name;
    EXPECT_EQ(json_bool(l, "lease_expired"), 0) << name;
    std::printf("%s: held by '%s', expiry %+.3f ms from the AcquireLease answer\n", name.c_str(),
                a.holder.c_str(), static_cast<double>(exp - a.expire_ns) / 1e6);
  }

  // RetainLease: the later expiry it returned (1.5 s later, so that the two expiries are told
  // apart by more than the tolerance).
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const GrpcLease r = lease_call({"retain", a.id}, "retain");
  ASSERT_GT(r.expire_ns, a.expire_ns + kSecond);
  for (const auto& [name, l] : phase("with the retained expiry", [&](const std::string& l) {
         return held_by(a.holder)(l) &&
                std::llabs(json_int(l, "lease_expire_time_ns") - r.expire_ns) < kSecond / 2;
       }))
    EXPECT_EQ(json_bool(l, "lease_expired"), 0) << name;

  // ReturnLease: nobody, and not expired.
  spgctl({"return", a.id}, "return");
  for (const auto& [name, l] : phase("free after ReturnLease", free_lease))
    EXPECT_EQ(json_bool(l, "lease_expired"), 0) << name << ": " << l;

  // A lease left to expire: held until its expiry, then no holder and lease_expired.
  const GrpcLease b = lease_call({"acquire"}, "acquire2");
  ASSERT_GT(b.expire_ns, 0);
  phase("held again", held_by(b.holder));
  const auto expired = phase("expired", [&](const std::string& l) {
    return free_lease(l) && json_bool(l, "lease_expired") == 1;
  });
  // Samples stamped a second after the expiry, so that "after it" has some.
  phase("stamped 1 s after the expiry",
        [&](const std::string& l) { return json_int(l, "timestamp_ns") >= b.expire_ns + kSecond; });
  for (Sub& s : subs) {
    // Every sample of this phase stamped well before the expiry the call returned shows the
    // holder; every one after it shows none.
    size_t before = 0, after = 0;
    for (const auto& l : lines_of(s.out, "state", id_)) {
      const long long ts = json_int(l, "timestamp_ns");
      if (ts <= b.expire_ns - kSecond / 2 && ts > b.expire_ns - 3 * kSecond) {
        ++before;
        EXPECT_TRUE(held_by(b.holder)(l)) << s.name << ": " << l;
      } else if (ts >= b.expire_ns + kSecond / 2) {
        ++after;
        EXPECT_TRUE(free_lease(l) && json_bool(l, "lease_expired") == 1) << s.name << ": " << l;
      }
    }
    EXPECT_GT(before, 0u) << s.name;
    EXPECT_GT(after, 0u) << s.name;
    const auto it = expired.find(s.name);
    if (it != expired.end())
      std::printf(
          "%s: first expired sample %+.3f ms after the returned expiry; %zu held "
          "samples before, %zu expired after\n",
          s.name.c_str(),
          static_cast<double>(json_int(it->second, "timestamp_ns") - b.expire_ns) / 1e6, before,
          after);
  }

  for (auto& s : subs) EXPECT_EQ(s.child->stop(), 0) << s.name << read_text(s.child->err());
  EXPECT_EQ(spgd_->stop(60), 0);

  // Cross-vendor: every Fast DDS line equals Cyclone's line of the same sample.
  std::map<long long, std::string> ref;
  for (const auto& l : lines_of(subs[0].out, "state", id_)) ref[json_int(l, "sequence_number")] = l;
  for (size_t i = 1; i < subs.size(); ++i) {
    size_t common = 0, equal = 0, held = 0;
    for (const auto& l : lines_of(subs[i].out, "state", id_)) {
      const auto it = ref.find(json_int(l, "sequence_number"));
      if (it == ref.end()) continue;
      ++common;
      equal += it->second == l ? 1 : 0;
      held += json_bool(l, "lease_held") == 1 ? 1 : 0;
    }
    EXPECT_GT(held, 0u) << subs[i].name;
    EXPECT_EQ(equal, common) << subs[i].name << ": lines equal to Cyclone's";
    std::printf("%s: %zu state samples also at Cyclone, %zu equal, %zu with a holder\n",
                subs[i].name.c_str(), common, equal, held);
  }
}

}  // namespace
}  // namespace spg::interop
