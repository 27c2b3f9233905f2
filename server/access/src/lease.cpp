#include "spg/access/lease.hpp"

#include <openssl/crypto.h>
#include <openssl/rand.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "spg/core/error.hpp"

namespace spg::access {
namespace {

using std::chrono::duration_cast;
using std::chrono::milliseconds;

std::string random_id() {
  unsigned char bytes[16];
  if (RAND_bytes(bytes, sizeof bytes) != 1) {
    throw Unavailable("RANDOM_FAILED", "no random bytes for a lease id (libcrypto)");
  }
  std::string hex;
  char buf[3];
  for (unsigned char b : bytes) {
    std::snprintf(buf, sizeof buf, "%02x", b);
    hex += buf;
  }
  return hex;
}

bool same(const std::string& a, const std::string& b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string seconds(milliseconds ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", static_cast<double>(ms.count()) / 1000.0);
  return buf;
}

}  // namespace

LeaseManager::LeaseManager(milliseconds timeout, LeaseClock clock)
    : timeout_(timeout), clock_(std::move(clock)) {}

std::chrono::steady_clock::time_point LeaseManager::now() const {
  return clock_ ? clock_() : std::chrono::steady_clock::now();
}

Lease LeaseManager::issue_locked(const std::string& who) {
  id_ = random_id();
  holder_ = who;
  expires_ = now() + timeout_;
  publish_locked();
  return Lease{id_, holder_, timeout_};
}

void LeaseManager::publish_locked() {
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  snap_held_ = !id_.empty();
  snap_holder_ = holder_;
  snap_expires_ = expires_;
}

Lease LeaseManager::acquire(const std::string& who) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto t = now();
  if (!id_.empty() && t < expires_) {
    throw FailedPrecondition("LEASE_HELD", "the lease is held by '" + holder_ + "' (expires in " +
                                               seconds(duration_cast<milliseconds>(expires_ - t)) +
                                               " unless retained)");
  }
  spdlog::info("lease acquired by '{}' (timeout {})", who, seconds(timeout_));
  return issue_locked(who);
}

void LeaseManager::check_locked(const std::string& who, const std::string& id,
                                bool allow_expired) const {
  if (id_.empty()) {
    throw FailedPrecondition("LEASE_REQUIRED",
                             "this call needs the lease (metadata spg-lease) and nobody holds "
                             "it: AcquireLease first");
  }
  if (id.empty()) {
    throw FailedPrecondition(
        "LEASE_REQUIRED",
        "this call needs the lease (metadata spg-lease); it is held by '" + holder_ + "'");
  }
  if (!same(id, id_) || who != holder_) {
    throw FailedPrecondition("LEASE_NOT_HELD",
                             "that is not the current lease: it is held by '" + holder_ + "'");
  }
  if (!allow_expired && now() >= expires_) {
    throw FailedPrecondition("LEASE_EXPIRED", "the lease of '" + holder_ +
                                                  "' expired (not retained within " +
                                                  seconds(timeout_) + "): AcquireLease again");
  }
}

Lease LeaseManager::retain(const std::string& who, const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  check_locked(who, id, false);
  expires_ = now() + timeout_;
  publish_locked();
  return Lease{id_, holder_, timeout_};
}

void LeaseManager::give_back(const std::string& who, const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  check_locked(who, id, true);
  spdlog::info("lease returned by '{}'", who);
  id_.clear();
  holder_.clear();
  publish_locked();
}

Lease LeaseManager::take(const std::string& who, std::string* previous_holder) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string previous = id_.empty() ? std::string() : holder_;
  if (previous_holder != nullptr) {
    *previous_holder = previous;
  }
  spdlog::warn("lease taken by '{}' from '{}'", who, previous.empty() ? "nobody" : previous);
  return issue_locked(who);
}

void LeaseManager::require(const std::string& who, const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  check_locked(who, id, false);
}

LeaseStatus LeaseManager::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LeaseStatus s;
  if (id_.empty()) {
    return s;
  }
  const auto t = now();
  s.held = true;
  s.holder = holder_;
  s.expired = t >= expires_;
  if (!s.expired) {
    s.remaining = duration_cast<milliseconds>(expires_ - t);
  }
  return s;
}

LeaseStatus LeaseManager::snapshot() const {
  LeaseStatus s;
  std::chrono::steady_clock::time_point expires{};
  {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    if (!snap_held_) {
      return s;
    }
    s.holder = snap_holder_;
    expires = snap_expires_;
  }
  const auto t = now();
  s.held = true;
  s.expired = t >= expires;
  if (!s.expired) {
    s.remaining = duration_cast<milliseconds>(expires - t);
  }
  return s;
}

}  // namespace spg::access
