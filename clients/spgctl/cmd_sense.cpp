// sense, profiles list|show.
#include "app.hpp"
#include "format.hpp"
#include "output.hpp"

namespace spg::ctl {

namespace {

struct SenseArgs {
  std::vector<double> pressures;
  bool no_release = false;
  bool per_side = false;
  unsigned settle_reads = 0;
  double settle_tolerance_kpa = 0.0;
  unsigned settle_timeout_ms = 0;
  unsigned frames = 0;
  std::string name;
  bool ramp = false;
  double ramp_rate_kpa_per_s = 0.0;
};

}  // namespace

void add_sense_commands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<SenseArgs>();
  auto* sense =
      app.add_subcommand("sense", "run a pressure sweep and sense the object's stiffness");
  sense
      ->add_option("--pressures", a->pressures,
                   "sweep pressures in kPa, e.g. 0,20,40 (default: the study's 0..100 by 10)")
      ->delimiter(',');
  sense->add_flag("--no-release", a->no_release,
                  "step up directly instead of releasing to 0 kPa between steps");
  sense->add_flag("--per-side", a->per_side, "use each actuator's own deflection");
  sense->add_option("--settle-reads", a->settle_reads,
                    "steady after this many reads in a row within tolerance (0: default)");
  sense->add_option("--settle-tolerance", a->settle_tolerance_kpa,
                    "settle tolerance |measured - commanded|, kPa (0: default)");
  sense->add_option("--settle-timeout-ms", a->settle_timeout_ms, "settle at most (0: default)");
  sense->add_option("--frames", a->frames, "stereo frames averaged per step (0: default)");
  sense->add_option("--name", a->name, "label stored with the profile");
  sense->add_flag("--ramp", a->ramp,
                  "continuous ramp to the largest pressure, captured at the camera's rate, "
                  "instead of settled steps");
  sense->add_option("--ramp-rate", a->ramp_rate_kpa_per_s,
                    "with --ramp: set-point ramp rate, kPa/s, up to 50 (0: default, 10)");
  sense->callback([&ctx, a] {
    v1::SenseStiffnessRequest request;
    for (double p : a->pressures) request.add_pressures_kpa(p);
    request.set_hold_between_steps(a->no_release);
    request.set_deflection_source(a->per_side ? v1::DEFLECTION_SOURCE_PER_SIDE
                                              : v1::DEFLECTION_SOURCE_UNSPECIFIED);
    request.set_settle_consecutive_reads(a->settle_reads);
    request.set_settle_tolerance_kpa(a->settle_tolerance_kpa);
    request.set_settle_timeout_ms(a->settle_timeout_ms);
    request.set_frames_per_step(a->frames);
    request.set_name(a->name);
    request.set_mode(a->ramp ? v1::SENSE_MODE_RAMP : v1::SENSE_MODE_UNSPECIFIED);
    request.set_ramp_rate_kpa_per_s(a->ramp_rate_kpa_per_s);
    const auto r = ctx.client().sense(request, ctx.progress());
    ctx.end_progress();
    ctx.print(r, [&] { print_profile(ctx.out, r.profile()); });
  });

  auto* profiles = app.add_subcommand("profiles", "stored stiffness profiles");
  profiles->require_subcommand(1);
  auto limit = std::make_shared<unsigned>(0);
  auto* list = profiles->add_subcommand("list", "profiles, newest first");
  list->add_option("--limit", *limit, "at most this many (0: all)");
  list->callback([&ctx, limit] {
    const auto r = ctx.client().list_profiles(*limit);
    ctx.print(r, [&] {
      Table t(
          {"id", "created", "name", "gap_mm", "width_mm", "steps", "accepted", "class", "score"});
      for (const auto& p : r.profiles()) {
        int accepted = 0;
        for (const auto& s : p.steps()) accepted += s.accepted() ? 1 : 0;
        t.add({p.id(), time_text(p.create_time()), p.name().empty() ? "-" : p.name(),
               num(p.gap_mm()), num(p.object_width_mm()), std::to_string(p.steps_size()),
               std::to_string(accepted),
               p.classification().label().empty() ? "-" : p.classification().label(),
               num(p.classification().score())});
      }
      t.print(ctx.out);
    });
  });
  auto id = std::make_shared<std::string>();
  auto* show = profiles->add_subcommand("show", "one profile (default: the latest)");
  show->add_option("id", *id, "profile id");
  show->callback([&ctx, id] {
    const auto p = ctx.client().get_profile(*id);
    ctx.print(p, [&] { print_profile(ctx.out, p); });
  });
}

}  // namespace spg::ctl
