#!/usr/bin/env bash
# Sets up (Debian packages), builds and runs the whole test suite. Fails loudly on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${SPG_PRESET:-default}"
bash deploy/setup.sh
cmake --preset "$preset"
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset" -j "$(nproc)"
