#!/bin/sh
# Puts every rig program (ehs-* and ehsctl) built in a CMake build tree into
# DEST, for programs whose folder has no install() rule yet: `cmake --install`
# ran first and whatever it installed is kept; each one copied here is named,
# so a missing install rule shows in the build log instead of a missing binary
# in the deployment.
# Usage: collect-binaries.sh BUILD_DIR DEST_BIN_DIR
set -eu
build="$1"
dest="$2"
mkdir -p "$dest"
find "$build" -type f -perm -u+x ! -path '*/CMakeFiles/*' \( -name 'ehs-*' -o -name ehsctl \) |
while read -r f; do
  name="$(basename "$f")"
  [ -e "$dest/$name" ] && continue
  if [ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" = '177ELF' ]; then
    install -s -m 0755 "$f" "$dest/$name"
    echo "collect-binaries: $name has no install() rule; copied from the build tree"
  fi
done
if [ -z "$(ls -A "$dest")" ]; then
  echo "collect-binaries: error: no rig program (ehs-*, ehsctl) in $build" >&2
  exit 1
fi
ls "$dest" | sed 's/^/collect-binaries: shipping /'
