#include "app.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "errors.hpp"
#include "output.hpp"
#include "progress.hpp"

namespace spg::ctl {

const client::Client& Context::client() {
  if (!client_) {
    client::ClientOptions options;
    options.address = global.address;
    options.timeout = std::chrono::milliseconds(std::llround(global.timeout_s * 1000.0));
    options.ca_file = global.ca_file;
    options.cert_file = global.cert_file;
    options.key_file = global.key_file;
    if (!global.token_file.empty()) options.token = client::read_token_file(global.token_file);
    if (global.lease != "auto") options.lease_id = global.lease;
    client_ = std::make_unique<client::Client>(options);
    if (global.lease == "auto") keeper_ = std::make_unique<client::LeaseKeeper>(*client_);
  }
  return keeper_ ? keeper_->client() : *client_;
}

client::ProgressFn Context::progress() {
  const ProgressMode mode = progress_mode(global.progress, global.stderr_is_tty, global.json);
  if (mode == ProgressMode::kNone) return {};
  view_ = std::make_shared<ProgressView>(err, mode);
  auto view = view_;
  return [view](const v1::OperationProgress& p) { view->show(p); };
}

void Context::end_progress() {
  if (view_) view_->finish();
}

void Context::print(const google::protobuf::Message& message, const std::function<void()>& human) {
  if (global.json) {
    const std::string json = to_json(message);
    out << json;
    if (json.empty() || json.back() != '\n') out << '\n';
  } else {
    human();
  }
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LocalError("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        bool stderr_is_tty) {
  Context ctx(out, err);
  ctx.global.stderr_is_tty = stderr_is_tty;
  CLI::App app("spgctl: command line client of spgd, the soft pneumatic gripper daemon", "spgctl");
  app.fallthrough();
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success; 1 the call failed (stderr: CODE: REASON: message; with --json a\n"
      "JSON object: code, code_number, reason, message, details); 2 usage error; 3 local failure\n"
      "(unreadable file, gnuplot). Progress of sense, grasp --closed-loop and fit-model --rig\n"
      "goes to stderr (--progress).");
  app.add_option("--address", ctx.global.address, "spgd address host:port")->capture_default_str();
  app.add_option("--timeout", ctx.global.timeout_s, "deadline of each call, seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--json", ctx.global.json,
               "print the response as proto3 JSON (proto field names, defaults included) and a "
               "failure as one JSON object on stderr");
  app.add_option("--progress", ctx.global.progress,
                 "progress of long operations on stderr: auto (bar on a terminal, lines "
                 "otherwise, none with --json), bar, lines, none")
      ->check(CLI::IsMember({"auto", "bar", "lines", "none"}))
      ->capture_default_str();
  app.add_option("--ca", ctx.global.ca_file,
                 "TLS: PEM file of the CA that signed spgd's certificate");
  app.add_option("--cert", ctx.global.cert_file, "mutual TLS: this client's certificate (PEM)");
  app.add_option("--key", ctx.global.key_file, "mutual TLS: this client's private key (PEM)");
  app.add_option("--token-file", ctx.global.token_file, "file holding a bearer token");
  app.add_option("--lease", ctx.global.lease,
                 "lease id for motions and model changes; 'auto': acquire it for this command, "
                 "retain it while it runs, return it after");

  add_system_commands(app, ctx);
  add_model_commands(app, ctx);
  add_sense_commands(app, ctx);
  add_grasp_commands(app, ctx);
  add_template_commands(app, ctx);
  add_plot_commands(app, ctx);
  add_camera_commands(app, ctx);
  add_lease_commands(app, ctx);

  // Name an unknown subcommand (CLI11 would only say that one is required).
  for (size_t i = 1; i < args.size(); ++i) {
    static const std::set<std::string> with_value{"--address",    "--timeout", "--progress",
                                                  "--ca",         "--cert",    "--key",
                                                  "--token-file", "--lease"};
    if (with_value.count(args[i]) != 0) {
      ++i;
      continue;
    }
    if (args[i].empty() || args[i][0] == '-') continue;
    const auto known = app.get_subcommands([&](CLI::App* sub) { return sub->check_name(args[i]); });
    if (known.empty()) {
      err << "spgctl: unknown subcommand '" << args[i] << "'\n(see spgctl --help)\n";
      return kExitUsage;
    }
    break;
  }
  // CLI11 wants argv in reverse order without the program name.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  if (!reversed.empty()) reversed.pop_back();
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    err << "spgctl: " << e.what() << "\n(see spgctl --help)\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    ctx.end_progress();
    report_local_error(ctx, "USAGE_ERROR", e.what());
    return kExitUsage;
  } catch (const client::RpcError& e) {
    ctx.end_progress();
    if (ctx.global.json)
      err << error_json(e) << '\n';
    else
      err << client::describe(e) << '\n';
    return kExitRpc;
  } catch (const std::exception& e) {  // LocalError and anything else from this side
    ctx.end_progress();
    report_local_error(ctx, "LOCAL_ERROR", e.what());
    return kExitLocal;
  }
  return kExitOk;
}

}  // namespace spg::ctl
