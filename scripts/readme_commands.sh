#!/usr/bin/env bash
# Runs every `build/carom ...` command of the README's shell examples as written, slow ones
# included (tests/cli/readme_test.cpp runs the quick ones in CI), in a scratch folder laid out
# like the source tree (scenes/ linked, outputs under out/). Exits non-zero at the first failure.
set -euo pipefail
src="$(cd "$(dirname "$0")/.." && pwd)"
bin="${CAROM:-$src/build/carom}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
ln -s "$src/scenes" "$work/scenes"
mkdir -p "$work/out"
cd "$work"
# the README's sh blocks, continuation lines joined, comments cut
awk '/^```sh/{sh=1; next} /^```/{sh=0; next} sh{sub(/ #.*/, ""); sub(/ +$/, ""); if (sub(/\\$/, "")) {c = c $0; next} print c $0; c=""}' \
    "$src/README.md" | grep '^build/carom ' | while IFS= read -r cmd; do
  echo "+ $cmd" >&2
  start=$SECONDS
  eval "$bin ${cmd#build/carom }" >/dev/null
  echo "  ok ($((SECONDS - start)) s)" >&2
done
echo "readme_commands: every README command ran" >&2
