#!/usr/bin/env bash
# lint.clang-format: every C++ file of the project is formatted as .clang-format says.
# Usage: clang_format.sh CLANG_FORMAT SOURCE_DIR. Lists the files that are not, and how.
set -euo pipefail
clang_format=$1
src=$2
. "$(dirname "$0")/cpp_files.sh"
mapfile -t files < <(spg_cpp_files '*.cpp' '*.hpp' '*.h' '*.cc')
if [ ${#files[@]} -eq 0 ]; then
  echo "lint.clang-format: no C++ files under $src" >&2
  exit 1
fi
"$clang_format" --version
cd "$src"
status=0
report=$("$clang_format" --style=file --dry-run -Werror "${files[@]}" 2>&1) || status=$?
if [ $status -eq 0 ] && [ -z "$report" ]; then
  echo "lint.clang-format: ${#files[@]} files clean"
  exit 0
fi
head -n 200 <<<"$report"
mapfile -t bad < <(sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: .*/\1/p' <<<"$report" | sort -u)
echo "lint.clang-format: ${#bad[@]} of ${#files[@]} files not formatted (clang-format -i FILE):"
printf '  %s\n' "${bad[@]}"
exit 1
