// fit-model, models list|show|activate.
#include "app.hpp"
#include "format.hpp"
#include "output.hpp"

namespace spg::ctl {

namespace {

struct FitArgs {
  std::string table;
  bool rig = false;
  std::vector<double> deflections{0.0, 8.0, 0.2};    // start stop step, mm (the study's grid)
  std::vector<double> pressures{10.0, 100.0, 10.0};  // start stop step, kPa
  std::string name;
  bool activate = false;
  double outlier_t = 0.0;
  std::string side = "both";
};

/// --side: which finger a model is for (both: the two, as before per-finger models).
CLI::Option* add_side_option(CLI::App* cmd, std::string& side, const char* what) {
  return cmd->add_option("--side", side, what)
      ->check(CLI::IsMember({"left", "right", "both"}))
      ->capture_default_str();
}

v1::FingerSide side_of(const std::string& side) {
  if (side == "left") return v1::FINGER_SIDE_LEFT;
  if (side == "right") return v1::FINGER_SIDE_RIGHT;
  return v1::FINGER_SIDE_UNSPECIFIED;
}

void fit(Context& ctx, const FitArgs& a) {
  v1::FitSPAModelRequest request;
  if (a.rig) {
    auto* g = request.mutable_rig_grid();
    g->set_deflection_start_mm(a.deflections[0]);
    g->set_deflection_stop_mm(a.deflections[1]);
    g->set_deflection_step_mm(a.deflections[2]);
    g->set_pressure_start_kpa(a.pressures[0]);
    g->set_pressure_stop_kpa(a.pressures[1]);
    g->set_pressure_step_kpa(a.pressures[2]);
  } else {
    request.set_table_csv(read_text_file(a.table));
  }
  request.set_name(a.name);
  request.set_activate(a.activate);
  request.set_outlier_t(a.outlier_t);
  request.set_side(side_of(a.side));
  // The rig runs point by point: follow it (FitSPAModelStream).
  const auto r =
      a.rig ? ctx.client().fit_model(request, ctx.progress()) : ctx.client().fit_model(request);
  ctx.end_progress();
  ctx.print(r, [&] {
    print_model(ctx.out, r.model());
    if (r.model().rejected_points().empty()) print_rejected(ctx.out, r.rejected_points());
  });
}

}  // namespace

void add_model_commands(CLI::App& app, Context& ctx) {
  auto a = std::make_shared<FitArgs>();
  auto* fit_cmd = app.add_subcommand("fit-model", "fit and store an SPA model");
  auto* table =
      fit_cmd->add_option("--table", a->table, "calibration CSV: delta_s_mm,pressure_kpa,force_n");
  auto* rig = fit_cmd->add_flag("--rig", a->rig, "run the calibration rig instead of a table");
  table->excludes(rig);
  fit_cmd->add_option("--deflections", a->deflections, "rig grid START STOP STEP, mm")
      ->expected(3)
      ->needs(rig)
      ->capture_default_str();
  fit_cmd->add_option("--pressures", a->pressures, "rig grid START STOP STEP, kPa")
      ->expected(3)
      ->needs(rig)
      ->capture_default_str();
  fit_cmd->add_option("--name", a->name, "name of the new model");
  fit_cmd->add_flag("--activate", a->activate, "make the new model the active one");
  fit_cmd->add_option("--outlier-t", a->outlier_t,
                      "outlier threshold (studentized residual), 0: server default");
  add_side_option(fit_cmd, a->side,
                  "the finger the model is for (--activate: its active model); a --rig fit only "
                  "for the rig's side or both");
  fit_cmd->callback([&ctx, a, table, rig] {
    if (table->count() == 0 && rig->count() == 0) {
      throw UsageError("fit-model: give --table or --rig");
    }
    fit(ctx, *a);
  });

  auto* models = app.add_subcommand("models", "stored SPA models");
  models->require_subcommand(1);
  models->add_subcommand("list", "all models, newest first")->callback([&ctx] {
    const auto r = ctx.client().list_models();
    ctx.print(r, [&] {
      // Which finger a model is active for comes from the state (the JSON output is the
      // listing as the daemon sends it).
      const auto state = ctx.client().get_state().state();
      Table t({"id", "active", "source", "name", "lines", "created"});
      for (const auto& m : r.models()) {
        const bool left = m.id() == state.left_active_model_id();
        const bool right = m.id() == state.right_active_model_id();
        t.add({m.id(),
               left && right ? "both"
               : left        ? "left"
               : right       ? "right"
                             : "",
               m.source(), m.name().empty() ? "-" : m.name(), std::to_string(m.lines_size()),
               time_text(m.create_time())});
      }
      t.print(ctx.out);
    });
  });
  auto id = std::make_shared<std::string>();
  auto* show = models->add_subcommand("show", "one model (default: the active one)");
  show->add_option("id", *id, "model id");
  show->callback([&ctx, id] {
    const auto m = ctx.client().get_model(*id);
    ctx.print(m, [&] { print_model(ctx.out, m); });
  });
  auto* act = models->add_subcommand("activate", "make a model the active one");
  act->add_option("id", *id, "model id")->required();
  auto side = std::make_shared<std::string>("both");
  add_side_option(act, *side, "the finger whose active model it becomes");
  act->callback([&ctx, id, side] {
    const auto m = ctx.client().set_active_model(*id, side_of(*side));
    ctx.print(m, [&] {
      ctx.out << "active model (" << *side << (*side == "both" ? " fingers" : " finger")
              << "): " << m.id() << '\n';
    });
  });
}

}  // namespace spg::ctl
