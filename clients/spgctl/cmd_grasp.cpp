// grasp --force N | --deformation MM | --pressure KPA.
#include "app.hpp"
#include "format.hpp"
#include "output.hpp"

namespace spg::ctl {

namespace {

struct GraspArgs {
  double force_n = 0.0;
  double deformation_mm = 0.0;
  double pressure_kpa = 0.0;
  std::string profile;
  bool dry_run = false;
  bool closed_loop = false;
  unsigned max_iterations = 0;
  double tolerance = 0.0;
};

void print_grasp(std::ostream& out, const v1::GraspResponse& r) {
  Fields f;
  f.add("profile", r.profile_id());
  f.add("outcome", outcome_text(r.outcome()));
  f.add("plan",
        num(r.plan().pressure_kpa(), 2) + " kPa -> deformation " +
            num(r.plan().predicted_deformation_mm()) + " mm, force " +
            num(r.plan().predicted_force_n()) + " N" +
            (r.plan().extrapolated() ? " (extrapolated beyond the calibrated deflection)" : ""));
  f.add("applied_pressure_kpa", num(r.applied_pressure_kpa(), 2));
  f.add("measured_deflection_mm", num(r.measured_deflection_mm()));
  f.add("measured_deformation_mm", num(r.measured_deformation_mm()));
  f.add("measured_force_n", num(r.measured_force_n()));
  if (!r.revised_profile_id().empty()) f.add("revised_profile", r.revised_profile_id());
  f.print(out);
  if (r.iterations().empty()) return;
  Table t({"iteration", "pressure_kpa", "deflection_mm", "deformation_mm", "force_n", "error"});
  int i = 0;
  for (const auto& it : r.iterations()) {
    t.add({std::to_string(++i), num(it.applied_pressure_kpa(), 2), num(it.measured_deflection_mm()),
           num(it.measured_deformation_mm()), num(it.measured_force_n()), num(it.error(), 4)});
  }
  t.print(out);
}

}  // namespace

void add_grasp_commands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<GraspArgs>();
  auto* grasp = app.add_subcommand("grasp", "grasp the object to a target on a stored profile");
  auto* force = grasp->add_option("--force", a->force_n, "target force, N");
  auto* deformation =
      grasp->add_option("--deformation", a->deformation_mm, "target deformation of the object, mm");
  auto* pressure = grasp->add_option("--pressure", a->pressure_kpa, "raw pressure, kPa");
  force->excludes(deformation)->excludes(pressure);
  deformation->excludes(pressure);
  grasp->add_option("--profile", a->profile, "profile id (default: the latest)");
  grasp->add_flag("--dry-run", a->dry_run, "plan only, do not move");
  grasp->add_flag("--closed-loop", a->closed_loop, "correct the pressure from measured deflection");
  grasp->add_option("--max-iterations", a->max_iterations, "closed-loop bound (0: default)");
  grasp->add_option("--tolerance", a->tolerance,
                    "closed-loop tolerance in the target's unit (0: default)");
  grasp->callback([&ctx, a, force, deformation, pressure] {
    v1::GraspRequest request;
    if (force->count()) {
      request.set_target_force_n(a->force_n);
      request.set_tolerance_n(a->tolerance);
    } else if (deformation->count()) {
      request.set_target_deformation_mm(a->deformation_mm);
      request.set_tolerance_mm(a->tolerance);
    } else if (pressure->count()) {
      request.set_target_pressure_kpa(a->pressure_kpa);
    } else {
      throw UsageError("grasp: give one of --force, --deformation, --pressure");
    }
    request.set_profile_id(a->profile);
    request.set_dry_run(a->dry_run);
    request.set_closed_loop(a->closed_loop);
    request.set_max_iterations(a->max_iterations);
    // A closed loop runs iteration by iteration: follow it (GraspStream).
    const bool follow = a->closed_loop && !a->dry_run;
    const auto r =
        follow ? ctx.client().grasp(request, ctx.progress()) : ctx.client().grasp(request);
    ctx.end_progress();
    ctx.print(r, [&] { print_grasp(ctx.out, r); });
  });
}

}  // namespace spg::ctl
