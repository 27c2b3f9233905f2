#include "bench_common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace spg::bench {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[std::min(i, v.size() - 1)];
}

double process_cpu_s(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return NAN;
  // Fields after the command (which may hold spaces) in parentheses: utime is the 14th field.
  const auto close = line.rfind(')');
  if (close == std::string::npos) return NAN;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  double utime = NAN, stime = NAN;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stod(field);
    if (i == 15) stime = std::stod(field);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

EchoServer::EchoServer(const std::filesystem::path& dir, const std::string& echo_path) {
  const auto file = dir / "echo.address";
  std::filesystem::remove(file);
  process_ = std::make_unique<test::Process>(
      std::vector<std::string>{echo_path, "--address-file", file.string()},
      test::SpawnOptions{dir / "echo.log", {}, {}});
  address_ = test::wait_for_address(file, *process_, std::chrono::seconds(30));
  if (address_.empty()) throw std::runtime_error("spg-bench-echo did not serve");
}

EchoServer::~EchoServer() { process_->stop(); }

void Table::row(const std::string& work, const std::string& spg, const std::string& baseline,
                double ratio, const std::string& goal) {
  rows_.push_back("| " + work + " | " + spg + " | " + baseline + " | " +
                  (std::isnan(ratio) ? std::string() : fmt("%.2fx", ratio)) + " | " + goal + " |");
  std::printf("[bench] %s\n", rows_.back().c_str());
  std::fflush(stdout);
}

void Table::print() const {
  std::printf("\n| work | spg | baseline | ratio | goal |\n| --- | --- | --- | --- | --- |\n");
  for (const auto& r : rows_) std::printf("%s\n", r.c_str());
  if (failed_) std::printf("[bench] FAILED (see above)\n");
  std::fflush(stdout);
}

void Table::fail(const std::string& what) {
  std::printf("FAIL [bench] %s\n", what.c_str());
  std::fflush(stdout);
  failed_ = true;
}

std::string fmt(const char* format, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, format);
  std::vsnprintf(buf, sizeof buf, format, ap);
  va_end(ap);
  return buf;
}

CommonArgs parse_common(int argc, char** argv) {
  CommonArgs a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--quick")
      a.quick = true;
    else if (s == "--work" && i + 1 < argc)
      a.work = argv[++i];
    else
      a.rest.push_back(s);
  }
  return a;
}

}  // namespace spg::bench
