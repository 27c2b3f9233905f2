// spgctl: see app.hpp.
#include <unistd.h>

#include <iostream>

#include "app.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  return spg::ctl::run(args, std::cout, std::cerr, ::isatty(STDERR_FILENO) == 1);
}
