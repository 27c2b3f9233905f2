#include "spg/dds/domain.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace spg::dds {

std::string dds_error(const char* what, dds_return_t rc) {
  return std::string(what) + ": " + dds_strretcode(rc);
}

namespace {

bool read_file(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = "cannot read Cyclone DDS config '" + path + "': " + std::strerror(errno);
    return false;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  *text = buf.str();
  // Cyclone 0.10 accepts a truncated file and then runs on its defaults (any interface):
  // require the root element to be closed.
  size_t at = 0;
  while ((at = text->find('<', at)) != std::string::npos) {
    const bool comment = text->compare(at, 4, "<!--") == 0;
    if (!comment && text->compare(at, 2, "<?") != 0) {
      break;
    }
    at = text->find(comment ? "-->" : "?>", at);
  }
  const size_t name_end = at == std::string::npos ? at : text->find_first_of(" \t\r\n/>", at);
  if (name_end == std::string::npos ||
      text->find("</" + text->substr(at + 1, name_end - at - 1), name_end) == std::string::npos) {
    *error = "Cyclone DDS config '" + path + "' is not complete XML (no closed root element)";
    return false;
  }
  return true;
}

}  // namespace

bool open_participant(uint32_t domain_id, const std::string& config_path, DdsParticipant* out,
                      std::string* error) noexcept {
  return open_participant(domain_id, config_path, SecurityFiles{}, out, error);
}

bool open_participant(uint32_t domain_id, const std::string& config_path,
                      const SecurityFiles& security, DdsParticipant* out,
                      std::string* error) noexcept {
  try {
    DdsQos qos;
    if (security.any()) {
      *error = check_security(security);
      if (!error->empty()) {
        return false;
      }
      set_security_qos(security, qos.get());
    }
    if (domain_id > kMaxDomainId) {
      *error = "DDS domain id " + std::to_string(domain_id) + " out of range 0.." +
               std::to_string(kMaxDomainId);
      return false;
    }
    if (!config_path.empty()) {
      std::string xml;
      if (!read_file(config_path, &xml, error)) {
        return false;
      }
      const dds_entity_t dom = dds_create_domain(domain_id, xml.c_str());
      if (dom > 0) {
        out->domain = DdsEntity(dom);
      } else if (dom != DDS_RETCODE_PRECONDITION_NOT_MET) {  // NOT_MET: open already, reuse it
        *error = dds_error(
            ("DDS domain " + std::to_string(domain_id) + " with config '" + config_path + "'")
                .c_str(),
            dom);
        return false;
      }
    }
    const dds_entity_t pp = dds_create_participant(domain_id, qos.get(), nullptr);
    if (pp < 0) {
      *error = dds_error(
          ((security.any() ? "secure DDS participant on domain " : "DDS participant on domain ") +
           std::to_string(domain_id))
              .c_str(),
          pp);
      return false;
    }
    out->participant = DdsEntity(pp);
    return true;
  } catch (const std::exception& e) {  // allocation failure only
    *error = e.what();
    return false;
  }
}

namespace {

// XCDR1 (plain CDR): the representation of @final types that every DDS implementation reads
// (Fast DDS 2.x, ROS 2's middlewares). Explicit, so no reader or writer offers XCDR2 only.
void set_xcdr1(const DdsQos& qos) {
  const dds_data_representation_id_t xcdr1 = DDS_DATA_REPRESENTATION_XCDR1;
  dds_qset_data_representation(qos.get(), 1, &xcdr1);
}

}  // namespace

DdsQos state_qos(int32_t depth) {
  DdsQos qos;
  set_xcdr1(qos);
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  return qos;
}

DdsQos durable_qos(int32_t depth) {
  DdsQos qos;
  set_xcdr1(qos);
  dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos.get(), DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, depth);
  // Cyclone keeps for late joiners what the durability service history says (default: last 1),
  // even for transient local without a durability service: it must match the history depth.
  dds_qset_durability_service(qos.get(), 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return qos;
}

}  // namespace spg::dds
