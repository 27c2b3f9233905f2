// spg-telemetry with a stdout nobody reads (a paused pager): the listeners keep taking samples,
// at most 10000 lines wait for the blocked main thread, and every sample beyond that is counted
// on stderr as not printed, so printed + not printed = received, with memory bounded.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <regex>
#include <string>

#include "scenario.hpp"
#include "spg/test/files.hpp"

namespace spg::ddstest {
namespace {

using DdsStream = DdsScenario;

TEST_F(DdsStream, ABlockedStdoutKeepsAtMostTenThousandLinesAndCountsTheRest) {
  const std::filesystem::path fifo = path("sub.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // Our read end first, so that the subscriber's open of its stdout does not block; nothing is
  // read from it until the publisher is done.
  const int rfd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
  ASSERT_GE(rfd, 0);
  test::SpawnOptions o;
  o.stdout_file = fifo;
  o.stderr_file = path("sub.err");
  o.env = {cyclone_env(config_)};
  Process sub({client(), "--config", config_.string(), "--topic", "state", "--json", "--stats",
               "--duration", "120", "--idle-timeout", "2"},
              o);
  // 4 kHz for 6 s of state only: about 24000 samples, well over the 10000 lines kept (also when
  // a loaded or sanitized run publishes slower).
  Process pub =
      spawn({testpub(), "--config", config_, "--rate", "4000", "--sweeps", "0",
             "--wait-subscribers", "1", "--wait-timeout", "60", "--warmup", "6", "--linger", "0"},
            "pub");
  const ExitStatus pe = pub.wait(seconds(100));
  ASSERT_TRUE(pe.ok()) << "test publisher: " << pe.describe();

  // Now read everything: the subscriber prints what it kept, then ends (idle timeout).
  ASSERT_EQ(::fcntl(rfd, F_SETFL, 0), 0);
  std::string out;
  char buf[65536];
  for (ssize_t n; (n = ::read(rfd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(n));
  ::close(rfd);
  const ExitStatus se = sub.wait(seconds(60));
  EXPECT_TRUE(se.ok()) << "subscriber did not end by itself: " << se.describe();
  std::ofstream(path("sub.out")) << out;

  const auto printed = lines_of(path("sub.out"), "state").size();
  const std::string st = stats_line(path("sub.out"), "state");
  const double received = json_num(st, "received");
  std::uint64_t not_printed = 0;
  const std::regex note(R"(spg-telemetry: state: (\d+) lines not printed \(output too slow\))");
  for (const auto& l : test::read_lines(path("sub.err"))) {
    std::smatch m;
    if (std::regex_search(l, m, note)) not_printed += std::stoull(m[1].str());
  }
  std::printf("received %.0f, printed %zu, not printed %llu\n", received, printed,
              static_cast<unsigned long long>(not_printed));
  EXPECT_GT(received, 11000) << st;
  // What waits for the main thread is bounded: the 10000 kept lines plus what the pipe and stdio
  // took before the main thread blocked (64 KiB of about 400-byte lines, a few hundred).
  EXPECT_LE(printed, 10000u + 1000u);
  EXPECT_GT(not_printed, 0u) << "the drop is said on stderr";
  EXPECT_EQ(static_cast<double>(printed + not_printed), received) << st;
}

}  // namespace
}  // namespace spg::ddstest
