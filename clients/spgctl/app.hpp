#pragma once
// spgctl: every RPC of spgd's spg.v1 Gripper service as a subcommand.
//
// Exit status: 0 success; 1 the call failed (stderr: "CODE: REASON: message", or with --json one
// JSON object {"code", "code_number", "reason", "message", "details"}); 2 usage error; 3 a local
// failure (unreadable file, plotting tool failed).
#include <google/protobuf/message.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "spg/client/client.hpp"

namespace spg::ctl {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRpc = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitLocal = 3;

/// A failure on this side of the wire (file, tool, bad value found after parsing).
class LocalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// Arguments that parse but do not make sense together.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GlobalOptions {
  std::string address = "127.0.0.1:50051";
  double timeout_s = 60.0;
  bool json = false;
  std::string progress = "auto";  ///< progress.hpp
  bool stderr_is_tty = false;     ///< set by main() for the real stderr
  std::string ca_file;            ///< TLS: the CA of spgd's certificate
  std::string cert_file;          ///< mutual TLS: this client's certificate and key
  std::string key_file;
  std::string token_file;  ///< bearer token, read from this file (never from the command line)
  std::string lease;       ///< lease id sent with each call; "auto": acquire, keep, return
};

/// What a subcommand's action gets: the options, the streams and a client built on demand.
class Context {
 public:
  Context(std::ostream& out_stream, std::ostream& err_stream) : out(out_stream), err(err_stream) {}
  GlobalOptions global;
  std::ostream& out;
  std::ostream& err;
  const client::Client& client();
  /// The follower of a streamed operation's progress (--progress, progress.hpp), drawing on err.
  client::ProgressFn progress();
  /// Ends a progress bar's line (before the result is printed).
  void end_progress();
  /// Prints `message` as JSON when --json, else runs `human`.
  void print(const google::protobuf::Message& message, const std::function<void()>& human);

 private:
  std::unique_ptr<client::Client> client_;
  std::shared_ptr<class ProgressView> view_;
  std::unique_ptr<client::LeaseKeeper> keeper_;  ///< --lease auto; destroyed first
};

/// Each registers its subcommands; the actions run after parsing, inside run().
void add_system_commands(CLI::App& app, Context& ctx);    // info, state, release, stop, operations
void add_model_commands(CLI::App& app, Context& ctx);     // fit-model, models
void add_sense_commands(CLI::App& app, Context& ctx);     // sense, profiles
void add_grasp_commands(CLI::App& app, Context& ctx);     // grasp
void add_template_commands(CLI::App& app, Context& ctx);  // templates
void add_plot_commands(CLI::App& app, Context& ctx);      // plot
void add_camera_commands(CLI::App& app, Context& ctx);    // calibrate-camera
void add_lease_commands(CLI::App& app, Context& ctx);     // lease

/// Parses argv, runs the chosen subcommand, returns the exit status.
/// `stderr_is_tty`: err is a terminal (the progress bar's auto mode).
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
        bool stderr_is_tty = false);

/// One stereo view of a folder of calibration images: cam2 empty for a side-by-side image.
struct ImagePairFiles {
  std::string cam1, cam2;
};
/// The image files of a folder (png, jpg, jpeg, bmp, tif, tiff), by name: `<x>_cam1.<ext>` with
/// `<x>_cam2.<ext>` (or `_left` / `_right`) form a pair, any other file is a side-by-side pair.
/// Throws LocalError for an unreadable folder or a camera-1 file without its camera-2 file.
std::vector<ImagePairFiles> image_pairs_in(const std::string& folder);

/// Whole file as text; throws LocalError naming the path.
std::string read_text_file(const std::string& path);

/// From a compression-test table keeps delta_o_mm and the column `<label>_n` (or the single
/// force column, renamed to `<label>_n`). Throws UsageError when there is no such column.
std::string select_template_column(const std::string& csv, const std::string& label);

}  // namespace spg::ctl
