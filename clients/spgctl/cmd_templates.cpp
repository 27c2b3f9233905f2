// templates list|show LABEL|import --table CSV [--label L] [--replace].
#include <sstream>

#include "app.hpp"
#include "format.hpp"
#include "output.hpp"

namespace spg::ctl {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  return cells;
}

}  // namespace

std::string select_template_column(const std::string& csv, const std::string& label) {
  std::istringstream in(csv);
  std::string line;
  std::string out;
  long column = -1;
  bool header_seen = false;
  while (std::getline(in, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const auto cells = split_csv_line(line);
    if (!header_seen) {
      header_seen = true;
      const bool single = cells.size() == 2;
      for (size_t i = 1; i < cells.size(); ++i) {
        if (cells[i] == label + "_n") column = static_cast<long>(i);
      }
      if (column < 0 && single) column = 1;  // one force column: import it under `label`
      if (column < 0) throw UsageError("no column " + label + "_n in the table header: " + line);
      out += cells.empty() ? std::string("delta_o_mm") : cells[0];
      out += "," + label + "_n\n";
      continue;
    }
    if (static_cast<long>(cells.size()) <= column) {
      throw UsageError("table row has no column " + std::to_string(column + 1) + ": " + line);
    }
    out += cells[0] + "," + cells[static_cast<size_t>(column)] + "\n";
  }
  if (!header_seen) throw UsageError("the table has no header line");
  return out;
}

void add_template_commands(CLI::App& app, Context& ctx) {
  auto* templates = app.add_subcommand("templates", "compression-test templates");
  templates->require_subcommand(1);
  templates->add_subcommand("list", "all templates")->callback([&ctx] {
    const auto r = ctx.client().list_templates();
    ctx.print(r, [&] {
      Table t({"label", "source", "points", "max_deformation_mm", "max_force_n", "created"});
      for (const auto& tp : r.templates()) {
        const auto n = tp.points_size();
        t.add({tp.label(), tp.source(), std::to_string(n),
               n ? num(tp.points(n - 1).deformation_mm(), 2) : "-",
               n ? num(tp.points(n - 1).force_n(), 3) : "-", time_text(tp.create_time())});
      }
      t.print(ctx.out);
    });
  });
  auto label = std::make_shared<std::string>();
  auto* show = templates->add_subcommand("show", "one template's points");
  show->add_option("label", *label, "template label")->required();
  show->callback([&ctx, label] {
    const auto t = ctx.client().get_template(*label);
    ctx.print(t, [&] { print_template(ctx.out, t); });
  });

  struct ImportArgs {
    std::string table;
    std::string label;
    bool replace = false;
  };
  auto a = std::make_shared<ImportArgs>();
  auto* imp = templates->add_subcommand("import", "import templates from a compression-test table");
  imp->add_option("--table", a->table, "CSV: delta_o_mm,<label>_n,... ('#' comments)")->required();
  imp->add_option("--label", a->label,
                  "import only the column <label>_n (or the one force column, as <label>)");
  imp->add_flag("--replace", a->replace, "replace templates with the same label");
  imp->callback([&ctx, a] {
    v1::ImportTemplateRequest request;
    const std::string csv = read_text_file(a->table);
    request.set_table_csv(a->label.empty() ? csv : select_template_column(csv, a->label));
    request.set_replace(a->replace);
    const auto r = ctx.client().import_template(request);
    ctx.print(r, [&] {
      for (const auto& t : r.templates()) {
        ctx.out << "imported " << t.label() << " (" << t.points_size() << " points)\n";
      }
    });
  });
}

}  // namespace spg::ctl
