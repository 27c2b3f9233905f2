# Sourced by the lint scripts: the project's own C++ files, relative to the source directory $src.
# Tracked files when the tree is a git checkout (nothing generated is tracked), otherwise every
# C++ file outside build/ and .git/.
spg_cpp_files() {
  local pattern=("$@")
  if git -C "$src" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git -C "$src" ls-files -- "${pattern[@]}" | grep -v '^build/' || true
  else
    local names=()
    for p in "${pattern[@]}"; do names+=(-o -name "$p"); done
    (cd "$src" && find . \( -path ./build -o -path ./.git \) -prune -o -type f \
        \( -false "${names[@]}" \) -print | sed 's|^\./||' | sort)
  fi
}
