#!/bin/sh
# Checks (or with --fix applies) .clang-format on every C++ source file of the repository.
# Exit status 1 and the files' names when one is not formatted.
set -eu
cd "$(dirname "$0")/.."
if [ "${1:-}" = "--fix" ]; then
  git ls-files '*.cpp' '*.h' | xargs clang-format -i
  exit 0
fi
bad=0
for f in $(git ls-files '*.cpp' '*.h'); do
  if ! clang-format --dry-run -Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f"
    bad=1
  fi
done
exit $bad
