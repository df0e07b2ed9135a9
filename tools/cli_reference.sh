#!/bin/sh
# docs/cli.md quotes every program's --help between markers
#   <!-- help PROGRAM -->  ...  <!-- /help -->
# This regenerates those blocks from the built programs and compares the page with them (CTest
# cli_reference), or with --update writes the page, so the reference cannot drift from the code.
# What depends on the machine is normalised: the program's path in "Usage:", the source tree's
# path, and the memory default (half the physical memory).
#
# Usage: tools/cli_reference.sh BUILD_DIR [--update]
set -eu
build=$(cd "$1" && pwd)
src=$(cd "$(dirname "$0")/.." && pwd)
page="$src/docs/cli.md"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

programs=$(sed -n 's/^<!-- help \(gridshadow-[a-z]*\) -->$/\1/p' "$page")
[ -n "$programs" ] || { echo "error: $page: no <!-- help PROGRAM --> blocks"; exit 1; }
for p in $programs; do
  exe=$(find "$build/tools" -name "$p" -type f -perm -u+x | head -n 1)
  [ -n "$exe" ] || { echo "error: $p: not built in $build (docs/cli.md documents it)"; exit 1; }
  "$exe" --help >"$work/$p.raw" 2>&1 || { echo "error: $p --help failed"; cat "$work/$p.raw"; exit 1; }
  sed -e "s#^Usage: .*/$p #Usage: $p #" -e "s#$src#SOURCE_DIR#g" \
      -e 's#\(--max-memory UINT\)=[0-9]*#\1=HALF_RAM#' "$work/$p.raw" >"$work/$p.help"
done

# Every block replaced by the program's help, everything else as it is.
awk -v dir="$work" '
  /^<!-- help gridshadow-[a-z]* -->$/ {
    print; name = $3; print "```text"
    file = dir "/" name ".help"
    while ((getline line < file) > 0) print line
    close(file); print "```"; skipping = 1; next
  }
  /^<!-- \/help -->$/ { skipping = 0 }
  !skipping { print }
' "$page" >"$work/cli.md"

if [ "${2:-}" = "--update" ]; then
  cp "$work/cli.md" "$page"
  echo "wrote $page ($(echo $programs | wc -w) programs)"
elif diff -u "$page" "$work/cli.md"; then
  echo "docs/cli.md quotes the --help of $(echo $programs | wc -w) programs exactly"
else
  echo "FAIL: docs/cli.md differs from the programs' --help (above); tools/cli_reference.sh BUILD_DIR --update rewrites it"
  exit 1
fi
