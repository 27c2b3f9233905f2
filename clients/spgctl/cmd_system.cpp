// info, state, release, stop, operations.
#include "app.hpp"
#include "format.hpp"
#include "output.hpp"

namespace spg::ctl {

namespace {

void print_info(std::ostream& out, const v1::GetInfoResponse& r) {
  Fields f;
  f.add("gripper_id", r.gripper_id());
  f.add("daemon_version", r.daemon_version());
  f.add("api_version", r.api_version());
  f.add("driver",
        r.driver_kind() + (r.driver_description().empty() ? "" : ": " + r.driver_description()));
  const auto& c = r.capabilities();
  f.add("capabilities", std::string("camera ") + (c.camera() ? "yes" : "no") + ", rig " +
                            (c.calibration_rig() ? "yes" : "no") + ", pressure sensor " +
                            (c.pressure_sensor() ? "yes" : "no") + ", closed loop " +
                            (c.closed_loop() ? "yes" : "no"));
  const auto& l = r.limits();
  f.add("pressure_kpa", num(l.min_pressure_kpa(), 1) + " .. " + num(l.max_pressure_kpa(), 1));
  f.add("max_deflection_mm", num(l.max_deflection_mm(), 2));
  f.add("closed_loop_max_iterations", std::to_string(l.closed_loop_max_iterations()));
  f.add("max_sweep_steps", std::to_string(l.max_sweep_steps()));
  f.add("grpc / protobuf", r.grpc_version() + " / " + r.protobuf_version());
  f.add("started", time_text(r.start_time()));
  f.print(out);
}

void print_state(std::ostream& out, const v1::GripperState& s) {
  Fields f;
  f.add("gripper_id", s.gripper_id());
  f.add("state", state_kind_text(s.kind()));
  if (!s.operation().empty()) {
    f.add("operation", s.operation() + " " + s.operation_id() + "  step " +
                           std::to_string(s.step_index()) + "/" + std::to_string(s.step_count()));
  }
  f.add("pressure_kpa",
        num(s.pressure_kpa(), 2) + "  (commanded " + num(s.commanded_pressure_kpa(), 2) + ")");
  f.add("active_model", s.active_model_id().empty() ? "-" : s.active_model_id());
  f.add("left_model", s.left_active_model_id().empty() ? "-" : s.left_active_model_id());
  f.add("right_model", s.right_active_model_id().empty() ? "-" : s.right_active_model_id());
  f.add("latest_profile", s.latest_profile_id().empty() ? "-" : s.latest_profile_id());
  f.add("driver_state", s.driver_state());
  if (!s.last_error().empty()) f.add("last_error", s.last_error());
  if (!s.telemetry_conflict().empty()) f.add("telemetry_conflict", s.telemetry_conflict());
  if (s.lease().enabled())
    f.add("lease",
          s.lease().holder().empty()
              ? "free"
              : s.lease().holder() + (s.lease().expired()
                                          ? "  (expired)"
                                          : "  until " + time_text(s.lease().expire_time())));
  f.add("time", time_text(s.time()));
  f.print(out);
}

}  // namespace

void add_system_commands(CLI::App& app, Context& ctx) {
  app.add_subcommand("info", "daemon, driver, capabilities and limits")->callback([&ctx] {
    const auto r = ctx.client().get_info();
    ctx.print(r, [&] { print_info(ctx.out, r); });
  });
  app.add_subcommand("state", "the gripper's current state")->callback([&ctx] {
    const auto r = ctx.client().get_state();
    ctx.print(r, [&] { print_state(ctx.out, r.state()); });
  });
  app.add_subcommand("release", "vent to 0 kPa (refused while a motion runs)")->callback([&ctx] {
    const auto r = ctx.client().release();
    ctx.print(r, [&] { ctx.out << "released: " << num(r.pressure_kpa(), 2) << " kPa\n"; });
  });
  app.add_subcommand("stop", "vent now, interrupting any motion")->callback([&ctx] {
    const auto r = ctx.client().stop();
    ctx.print(r, [&] {
      ctx.out << "stopped: " << num(r.pressure_kpa(), 2) << " kPa, interrupted "
              << (r.interrupted_operation().empty() ? "nothing" : r.interrupted_operation())
              << '\n';
    });
  });
  auto* ops = app.add_subcommand("operations", "the operation log, newest first");
  auto limit = std::make_shared<unsigned>(20);
  ops->add_option("--limit", *limit, "how many (0: server default)")->capture_default_str();
  ops->callback([&ctx, limit] {
    const auto r = ctx.client().list_operations(*limit);
    ctx.print(r, [&] {
      Table t({"id", "name", "start", "end", "status", "reason", "result"});
      for (const auto& o : r.operations()) {
        t.add({o.id(), o.name(), time_text(o.start_time()), time_text(o.end_time()),
               o.status_code(), o.reason().empty() ? "-" : o.reason(),
               o.result_id().empty() ? "-" : o.result_id()});
      }
      t.print(ctx.out);
    });
  });
}

}  // namespace spg::ctl
