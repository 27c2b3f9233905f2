// plot PROFILE_ID --out FILE.png
#include <cstdlib>
#include <filesystem>

#include "app.hpp"
#include "plot.hpp"

namespace spg::ctl {

void add_plot_commands(CLI::App& app, Context& ctx) {
  struct PlotArgs {
    std::string profile;
    std::string out;
    std::string data_dir;
    std::string gnuplot = "gnuplot";
  };
  auto a = std::make_shared<PlotArgs>();
  auto* plot = app.add_subcommand(
      "plot", "PNG of a profile's force and stiffness over deformation, templates overlaid");
  plot->add_option("profile", a->profile, "profile id ('latest' or empty: the latest)");
  plot->add_option("--out", a->out, "PNG file to write")->required();
  plot->add_option("--data-dir", a->data_dir, "keep the data files and script here");
  plot->add_option("--gnuplot", a->gnuplot, "gnuplot executable")->capture_default_str();
  plot->callback([&ctx, a] {
    namespace fs = std::filesystem;
    const auto profile = ctx.client().get_profile(a->profile == "latest" ? "" : a->profile);
    const auto templates = ctx.client().list_templates();
    std::string dir = a->data_dir;
    bool temporary = false;
    if (dir.empty()) {
      std::string pattern = (fs::temp_directory_path() / "spgctl-plot-XXXXXX").string();
      if (!::mkdtemp(pattern.data())) throw LocalError("cannot create a temporary directory");
      dir = pattern;
      temporary = true;
    } else {
      fs::create_directories(dir);
    }
    const std::string png = fs::absolute(a->out).string();
    std::error_code ec;
    try {
      const std::string script = write_plot_files(dir, profile, templates, png);
      fs::remove(png, ec);
      run_gnuplot(a->gnuplot, script, dir);
    } catch (...) {
      if (temporary) fs::remove_all(dir, ec);
      throw;
    }
    if (temporary) fs::remove_all(dir, ec);
    if (!fs::exists(png) || fs::file_size(png) == 0) throw LocalError("gnuplot wrote no " + png);
    if (ctx.global.json) {
      ctx.out << "{\n  \"profile_id\": \"" << profile.id() << "\",\n  \"png\": \"" << png
              << "\"\n}\n";
    } else {
      ctx.out << "plot of " << profile.id() << " written to " << png << '\n';
    }
  });
}

}  // namespace spg::ctl
