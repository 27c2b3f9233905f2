// Builds without libFuzzer: feeds every file of the folders named on the command line (seed
// corpus, kept regressions) to the fuzz entry point once, in name order. A property that does not
// hold aborts, which fails the ctest. Then prints, per RPC of the service, the inputs that picked
// it and those answered OK, and fails when an RPC was picked by none (it has no seed).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_requests.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(argv[i], ec))
      if (entry.is_regular_file() && entry.path().filename() != ".gitkeep")
        inputs.push_back(entry.path());
  }
  std::sort(inputs.begin(), inputs.end());
  if (inputs.empty()) {
    std::fprintf(stderr, "replay: no inputs in the folders given\n");
    return 1;
  }
  for (const auto& path : inputs) {
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::printf("%s (%zu bytes)\n", path.filename().string().c_str(), bytes.size());
    std::fflush(stdout);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("replay: %zu input(s) passed\n", inputs.size());
  const auto* service = spg::fuzz_requests::gripper_service();
  const auto& tallies = spg::fuzz_requests::rpc_tallies();
  int unseeded = 0;
  for (int i = 0; i < service->method_count(); ++i) {
    const auto& t = tallies[static_cast<std::size_t>(i)];
    std::printf("  %-22s %3zu input(s), %3zu OK\n", service->method(i)->name().c_str(), t.inputs,
                t.ok);
    if (t.inputs == 0) {
      std::fprintf(stderr, "replay: no input picks %s (add seeds in make_corpus.cpp)\n",
                   service->method(i)->full_name().c_str());
      ++unseeded;
    }
  }
  return unseeded == 0 ? 0 : 1;
}
