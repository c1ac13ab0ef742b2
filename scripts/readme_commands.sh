#!/usr/bin/env bash
# Runs every `build/carom ...` command of the README's shell examples as written, slow ones
# included (tests/cli/readme_test.cpp runs the quick ones in CI), in a scratch folder laid out
# like the source tree (scenes/ and examples/ linked, outputs under out/). Commands on the real
# shots, which live outside the repository, run when CAROM_DATA names their folder (the one
# holding shots/) and are skipped with a note otherwise. Exits non-zero at the first failure.
#   scripts/readme_commands.sh
#   CAROM_DATA=/path/to/real3c scripts/readme_commands.sh
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
bin="${CAROM:-$src/build/carom}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
ln -s "$src/scenes" "$work/scenes"
ln -s "$src/examples" "$work/examples"
mkdir -p "$work/out"
cd "$work"
# the README's sh blocks, continuation lines joined, comments cut
awk '/^```sh/{sh=1; next} /^```/{sh=0; next} sh{sub(/ #.*/, ""); sub(/ +$/, ""); if (sub(/\\$/, "")) {c = c $0; next} print c $0; c=""}' \
    "$src/README.md" | grep '^build/carom ' | while IFS= read -r cmd; do
  if [[ "$cmd" == *CAROM_DATA* && -z "${CAROM_DATA:-}" ]]; then
    echo "- $cmd (skipped: set CAROM_DATA to the real shots' folder)" >&2
    continue
  fi
  echo "+ $cmd" >&2
  start=$SECONDS
  eval "$bin ${cmd#build/carom }" >/dev/null
  echo "  ok ($((SECONDS - start)) s)" >&2
done
echo "readme_commands: every README command ran" >&2
