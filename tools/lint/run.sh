#!/usr/bin/env bash
# tools/lint/run.sh [--format-only|--tidy-only|--fix] [FILE...]
# Checks the project's own C++ sources (git ls-files '*.cpp' '*.hpp'; never generated code,
# which is not committed): clang-format --dry-run -Werror against .clang-format, then
# clang-tidy (.clang-tidy, warnings are errors) on every .cpp that the build compiles,
# using $KITE_BUILD_DIR/compile_commands.json (default build/). Exits non-zero on any finding.
# --fix rewrites the files instead: clang-format -i, then the fixes clang-tidy can apply
# itself (braces, const references, ...) one translation unit at a time (headers shared by
# several units must not be edited concurrently), then clang-format -i again; what
# remains is reported as usual.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build=${KITE_BUILD_DIR:-build}
jobs=${KITE_LINT_JOBS:-2}
do_format=1
do_tidy=1
fix=0
case "${1:-}" in
  --format-only) do_tidy=0; shift ;;
  --tidy-only) do_format=0; shift ;;
  --fix) fix=1; shift ;;
esac

files=()
if [ $# -gt 0 ]; then
  files=("$@")
else
  while IFS= read -r f; do
    case "$f" in
      idl/*|build*/*) continue ;;  # generated at build time / build trees
    esac
    [ -f "$f" ] && files+=("$f")
  done < <(git ls-files '*.cpp' '*.hpp')
fi
if [ ${#files[@]} -eq 0 ]; then
  echo "lint: no files"
  exit 0
fi

status=0
if [ $fix -eq 1 ]; then
  clang-format -i "${files[@]}"
fi
if [ $do_format -eq 1 ] && [ $fix -eq 0 ]; then
  echo "lint: clang-format on ${#files[@]} files"
  if ! clang-format --dry-run -Werror "${files[@]}"; then
    echo "lint: formatting differs (fix with clang-format -i <files>)" >&2
    status=1
  fi
fi

if [ $do_tidy -eq 1 ]; then
  db="$build/compile_commands.json"
  if [ ! -f "$db" ]; then
    echo "lint: $db missing; configure first (cmake -S . -B $build -G Ninja)" >&2
    exit 1
  fi
  tidy=()
  skipped=0
  for f in "${files[@]}"; do
    case "$f" in *.cpp) ;; *) continue ;; esac
    abs=$(realpath "$f")
    if grep -qF "\"file\": \"$abs\"" "$db"; then tidy+=("$abs"); else skipped=$((skipped + 1)); fi
  done
  echo "lint: clang-tidy on ${#tidy[@]} translation units ($skipped not in the build, skipped)"
  if [ $fix -eq 1 ] && [ ${#tidy[@]} -gt 0 ]; then
    for f in "${tidy[@]}"; do
      clang-tidy -p "$build" --quiet --fix --extra-arg=-Wno-unknown-warning-option "$f" \
        >/dev/null 2>&1 || true
    done
    clang-format -i "${files[@]}"
  fi
  if [ ${#tidy[@]} -gt 0 ]; then
    # GCC-only warning flags in the database are not clang-tidy's business.
    if ! printf '%s\0' "${tidy[@]}" |
        xargs -0 -n 1 -P "$jobs" clang-tidy -p "$build" --quiet \
          --extra-arg=-Wno-unknown-warning-option 2> >(grep -v -E '^[0-9]+ warnings? generated\.$' >&2); then
      echo "lint: clang-tidy findings" >&2
      status=1
    fi
  fi
fi
[ $status -eq 0 ] && echo "lint: clean"
exit $status
