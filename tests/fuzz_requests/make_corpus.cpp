// Writes the seed corpus of fuzz_requests: requests, one file each, named
// <rpc index>_<rpc>_<what>.bin; byte 0 is the RPC's index in the service descriptor, byte 1 the
// access mode (fuzz_requests.hpp), the rest the serialized request. Fails when an RPC of the
// service has no seed. Usage: make_fuzz_requests_corpus <folder> (the committed
// tests/fuzz_requests/corpus/ came from it).
#include <cstdio>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <string>
#include <vector>

#include "fuzz_requests.hpp"
#include "spg/v1/gripper.pb.h"

namespace {

using spg::fuzz_requests::kExpire;
using spg::fuzz_requests::kHeldLeasePlaceholder;
using spg::fuzz_requests::kHoldLease;
using spg::fuzz_requests::kLeases;

/// Leases enabled and the caller holding one: motions pass the lease check.
constexpr std::uint8_t kHeld = kLeases | kHoldLease;

std::string dir;
std::set<std::string> seeded;

/// One seed: the RPC `method` of the service (index from the descriptor), the access mode, bytes.
bool write_bytes(const std::string& method, const char* what, std::uint8_t mode,
                 const std::string& bytes) {
  const auto* m = spg::fuzz_requests::gripper_service()->FindMethodByName(method);
  if (m == nullptr) {
    std::fprintf(stderr, "make_corpus: no RPC %s\n", method.c_str());
    return false;
  }
  char prefix[8];
  std::snprintf(prefix, sizeof prefix, "%02d_", m->index());
  std::ofstream out(dir + "/" + prefix + method + "_" + what + ".bin", std::ios::binary);
  out << static_cast<char>(m->index()) << static_cast<char>(mode) << bytes;
  seeded.insert(method);
  return static_cast<bool>(out);
}

bool write(const std::string& method, const char* what, const google::protobuf::Message& request,
           std::uint8_t mode = kHeld) {
  return write_bytes(method, what, mode, request.SerializeAsString());
}

/// A binary PGM (OpenCV decodes it): w x h grey levels, a ramp.
std::string pgm(int w, int h) {
  std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  for (int i = 0; i < w * h; ++i) {
    s += static_cast<char>((i * 37) % 256);
  }
  return s;
}

/// An encoded w x h image of two grey halves (small: it compresses well).
std::string encoded(const char* ext, int w, int h) {
  cv::Mat m(h, w, CV_8UC3, cv::Scalar(40, 40, 40));
  m.colRange(w / 2, w).setTo(cv::Scalar(200, 200, 200));
  std::vector<unsigned char> bytes;
  cv::imencode(ext, m, bytes);
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s <folder>\n", argv[0]);
    return 2;
  }
  dir = argv[1];
  using namespace spg::v1;
  bool ok = true;

  FitSPAModelRequest fit;
  fit.set_table_csv(
      "delta_s_mm,pressure_kpa,force_n\n0,10,0.1\n1,10,0.05\n2,10,0.01\n0,20,0.3\n1,20,0.2\n"
      "2,20,0.1\n");
  fit.set_name("seed");
  ok &= write("FitSPAModel", "csv", fit);
  ok &= write_bytes("FitSPAModel", "non_utf8_csv", kHeld, std::string("\x0a\x02\xc3\x28", 4));
  FitSPAModelRequest table;
  for (double d : {0.0, 1.0, 2.0}) {
    for (double p : {10.0, 20.0}) {
      auto* pt = table.mutable_table()->add_points();
      pt->set_deflection_mm(d);
      pt->set_pressure_kpa(p);
      pt->set_force_n(0.02 * p - 0.05 * d);
    }
  }
  table.set_activate(true);
  ok &= write("FitSPAModel", "table", table);
  FitSPAModelRequest rig;
  auto* g = rig.mutable_rig_grid();
  g->set_deflection_stop_mm(1);
  g->set_deflection_step_mm(0.5);
  g->set_pressure_start_kpa(10);
  g->set_pressure_stop_kpa(30);
  g->set_pressure_step_kpa(10);
  ok &= write("FitSPAModel", "rig", rig);
  ok &= write("FitSPAModel", "rig_no_lease", rig, kLeases);  // LEASE_REQUIRED
  ok &= write("FitSPAModelStream", "rig", rig);
  ok &= write("FitSPAModelStream", "csv", fit);

  SenseStiffnessRequest sense;
  for (double p : {0.0, 20.0, 40.0}) {
    sense.add_pressures_kpa(p);
  }
  sense.set_name("seed");
  ok &= write("SenseStiffness", "sweep", sense);
  ok &= write("SenseStiffness", "expired_lease", sense, kHeld | kExpire);  // LEASE_EXPIRED
  ok &= write("SenseStiffnessStream", "sweep", sense);

  GraspRequest grasp;
  grasp.set_target_pressure_kpa(30);
  ok &= write("Grasp", "pressure", grasp);
  ok &= write("Grasp", "pressure_open_access", grasp, 0);
  GraspRequest force;
  force.set_target_force_n(1.0);
  force.set_closed_loop(true);
  ok &= write("Grasp", "force_closed", force);
  ok &= write("GraspStream", "force_closed", force);
  ok &= write("GraspStream", "pressure", grasp);

  ok &= write("Release", "release", ReleaseRequest());
  ok &= write("Stop", "stop", StopRequest(), kLeases);  // never needs the lease
  ok &= write("GetState", "state", GetStateRequest());
  ok &= write("GetState", "state_open_access", GetStateRequest(), 0);
  ok &= write("GetInfo", "info", GetInfoRequest());
  ListModelsRequest models;
  models.set_page_size(1);
  ok &= write("ListModels", "page", models);
  ok &= write_bytes("ListModels", "garbage", kHeld, std::string("\xff\xff\xff\xff\x0f\x0a\x7f", 7));
  ok &= write("GetModel", "active", GetModelRequest());
  SetActiveModelRequest active;
  active.set_id("model-1");
  ok &= write("SetActiveModel", "model_1", active);
  ListProfilesRequest profiles;
  profiles.set_limit(2);
  ok &= write("ListProfiles", "limit", profiles);
  ok &= write("GetProfile", "latest", GetProfileRequest());
  ListTemplatesRequest templates;
  templates.set_page_size(2);
  templates.set_page_token("2");
  ok &= write("ListTemplates", "page", templates);
  GetTemplateRequest tmpl;
  tmpl.set_label("medium");
  ok &= write("GetTemplate", "medium", tmpl);
  ImportTemplateRequest import;
  import.set_table_csv("delta_o_mm,soft_n,medium_n\n0.5,0.1,0.2\n1.0,0.2,0.5\n");
  import.set_replace(true);
  ok &= write("ImportTemplate", "csv", import);
  ListOperationsRequest ops;
  ops.set_page_size(3);
  ok &= write("ListOperations", "page", ops);
  DeleteModelRequest del_model;
  del_model.set_id("model-1");
  ok &= write("DeleteModel", "model_1", del_model);
  DeleteProfileRequest del_profile;
  del_profile.set_id("profile-1");
  ok &= write("DeleteProfile", "profile_1", del_profile);
  DeleteTemplateRequest del_template;
  del_template.set_label("thin");
  ok &= write("DeleteTemplate", "thin", del_template);

  // CalibrateCamera: three side-by-side PNG views of the mock camera's size (1280 x 720 a camera)
  // that show no board (BOARD_NOT_FOUND), one JPEG cam1/cam2 pair with views without the board
  // skipped (TOO_FEW_VIEWS), tiny PGM views (IMAGE_SIZE_MISMATCH), and views captured from the
  // mock's camera, which gives no images (NO_CAMERA_IMAGES).
  CalibrateCameraRequest images;
  for (int i = 0; i < 3; ++i) {
    auto* pair = images.mutable_images()->add_pairs();
    pair->set_cam1(encoded(".png", 2560, 720));
    pair->set_name("view " + std::to_string(i));
  }
  images.mutable_board()->set_inner_cols(9);
  images.mutable_board()->set_inner_rows(6);
  images.mutable_board()->set_square_mm(25);
  images.set_min_views(3);
  ok &= write("CalibrateCamera", "side_by_side_png", images);
  CalibrateCameraRequest split = images;
  split.mutable_images()->mutable_pairs()->DeleteSubrange(1, 2);  // one pair: a small seed
  split.mutable_images()->mutable_pairs(0)->set_cam1(encoded(".jpg", 1280, 720));
  split.mutable_images()->mutable_pairs(0)->set_cam2(encoded(".jpg", 1280, 720));
  split.set_skip_views_without_board(true);
  ok &= write("CalibrateCamera", "pairs_jpeg", split);
  CalibrateCameraRequest tiny = images;
  for (auto& pair : *tiny.mutable_images()->mutable_pairs()) {
    pair.set_cam1(pgm(16, 8));
  }
  ok &= write("CalibrateCamera", "tiny_pgm", tiny);
  CalibrateCameraRequest capture;
  capture.mutable_capture()->set_views(3);
  capture.mutable_capture()->set_interval_ms(10);
  *capture.mutable_board() = images.board();
  ok &= write("CalibrateCamera", "capture", capture);

  // Leases: acquire with none held (OK) and while held (LEASE_HELD); retain and return the held
  // lease (OK), a wrong one (LEASE_NOT_HELD) and an expired one; take it; every lease RPC with
  // leases disabled (LEASES_DISABLED).
  ok &= write("AcquireLease", "free", AcquireLeaseRequest(), kLeases);
  ok &= write("AcquireLease", "held", AcquireLeaseRequest());
  ok &= write("AcquireLease", "disabled", AcquireLeaseRequest(), 0);
  RetainLeaseRequest retain;
  retain.set_lease_id(kHeldLeasePlaceholder);
  ok &= write("RetainLease", "held", retain);
  ok &= write("RetainLease", "expired", retain, kHeld | kExpire);
  RetainLeaseRequest wrong;
  wrong.set_lease_id("00112233445566778899aabbccddeeff");
  ok &= write("RetainLease", "wrong", wrong);
  ReturnLeaseRequest give_back;
  give_back.set_lease_id(kHeldLeasePlaceholder);
  ok &= write("ReturnLease", "held", give_back);
  ok &= write("ReturnLease", "expired", give_back, kHeld | kExpire);
  ok &= write("ReturnLease", "disabled", give_back, 0);
  ok &= write("TakeLease", "held", TakeLeaseRequest());
  ok &= write("TakeLease", "free", TakeLeaseRequest(), kLeases);

  const auto* service = spg::fuzz_requests::gripper_service();
  for (int i = 0; i < service->method_count(); ++i) {
    if (seeded.count(service->method(i)->name()) == 0) {
      std::fprintf(stderr, "make_corpus: no seed for %s\n", service->method(i)->name().c_str());
      ok = false;
    }
  }
  return ok ? 0 : 1;
}
