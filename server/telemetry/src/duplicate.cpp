#include "duplicate.hpp"

#include <cstdio>
#include <cstring>

#include "spg/dds/domain.hpp"
#include "telemetry.h"

namespace spg::telemetry {

std::string guid_hex(const dds_guid_t& guid) {
  std::string out;
  char byte[3];
  for (const uint8_t b : guid.v) {
    std::snprintf(byte, sizeof byte, "%02x", b);
    out += byte;
  }
  return out;
}

bool DuplicateGuard::create(dds_entity_t participant, dds_entity_t state_topic,
                            dds_entity_t own_writer, std::string gripper_id, uint64_t margin,
                            std::string* error) {
  gripper_id_ = std::move(gripper_id);
  margin_ = margin;
  own_writer_ = own_writer;
  if (const dds_return_t rc = dds_get_guid(own_writer, &own_); rc < 0) {
    *error = spg::dds::dds_error("GUID of the state writer", rc);
    return false;
  }
  // Keep last 1 per instance: only the newest foreign sample of our key matters.
  spg::dds::DdsQos qos = spg::dds::state_qos(1);
  dds_qset_ignorelocal(qos.get(), DDS_IGNORELOCAL_PARTICIPANT);
  const dds_entity_t r = dds_create_reader(participant, state_topic, qos.get(), nullptr);
  if (r < 0) {
    *error = spg::dds::dds_error("DDS reader of our own state topic", r);
    return false;
  }
  reader_ = spg::dds::DdsEntity(r);
  return true;
}

std::string DuplicateGuard::writer() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return writer_;
}

std::optional<DuplicateReport> DuplicateGuard::step(uint64_t own_sequence) {
  const Finding f = poll(own_sequence);
  bool report = false;
  if (f.seen) {
    last_ = f;
    const bool first = foreign_.fetch_add(f.samples) == 0;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      writer_ = f.writer;
    }
    if (f.yield && countdown_ < 0) {
      peer_ = f.participant;
      countdown_ = kYieldPeriods;
    } else if (first && !f.yield) {
      report = true;  // we keep publishing: report now
    }
  }
  if (countdown_ >= 0 && !yielded_.load() && (peer_reads(peer_) || ++waited_ > kYieldWaitPeriods)) {
    if (countdown_-- == 0) {
      yielded_.store(true);
      report = true;
    }
  }
  if (!report) return std::nullopt;
  DuplicateReport r;
  r.writer = last_.writer;
  r.foreign_sequence = last_.sequence;
  r.own_sequence = own_sequence;
  r.yielded = yielded_.load();
  return r;
}

DuplicateGuard::Finding DuplicateGuard::poll(uint64_t own_sequence) {
  Finding f;
  if (!reader_.valid()) return f;
  constexpr int kMax = 16;
  void* samples[kMax] = {nullptr};
  dds_sample_info_t infos[kMax];
  const dds_return_t n = dds_take(reader_.get(), samples, infos, kMax, kMax);
  for (dds_return_t i = 0; i < n; ++i) {
    const auto* s = static_cast<const spg_dds_GripperState*>(samples[i]);
    if (!infos[i].valid_data || gripper_id_ != s->gripper_id) continue;
    f.seen = true;
    ++f.samples;
    f.sequence = s->sequence_number;
    dds_guid_t theirs{};
    if (dds_builtintopic_endpoint_t* ep =
            dds_get_matched_publication_data(reader_.get(), infos[i].publication_handle)) {
      theirs = ep->key;
      f.participant = ep->participant_key;
      f.writer = guid_hex(theirs);
      dds_builtintopic_free_endpoint(ep);
    }
    const uint64_t gap =
        own_sequence > f.sequence ? own_sequence - f.sequence : f.sequence - own_sequence;
    // Far apart: the one with the lower number started later and yields. Close: by GUID.
    f.yield = gap > margin_ ? f.sequence > own_sequence
                            : std::memcmp(own_.v, theirs.v, sizeof own_.v) > 0;
  }
  if (n > 0) dds_return_loan(reader_.get(), samples, n);
  return f;
}

bool DuplicateGuard::peer_reads(const dds_guid_t& participant) const {
  constexpr size_t kMax = 64;
  dds_instance_handle_t handles[kMax];
  const dds_return_t n = dds_get_matched_subscriptions(own_writer_, handles, kMax);
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(kMax); ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(own_writer_, handles[i]);
    if (ep == nullptr) continue;
    const bool same = std::memcmp(ep->participant_key.v, participant.v, sizeof participant.v) == 0;
    dds_builtintopic_free_endpoint(ep);
    if (same) return true;
  }
  return false;
}

}  // namespace spg::telemetry
