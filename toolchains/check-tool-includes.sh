#!/usr/bin/env bash
# The include rule of tools/ (the engine's is in check-engine-binaries.sh):
#   tools/<sub>/ (a subcommand)  may include its own folder, tools/common/, tools/lib/ and
#                                tools/hpe/commands.h (the entry points), never another subcommand;
#   tools/lib/<name>/            may include tools/common/ and tools/lib/;
#   tools/common/                may include tools/common/ only;
#   tools/hpe/                   (the command table) may include tools/hpe/ only.
# With --tests, DIR is tests/: tests/<name>/ may include tools/common/, tools/lib/,
# tools/hpe/commands.h and the subcommand folder of the same name (tests/synth -> tools/synth/).
# Usage: check-tool-includes.sh [--tests] DIR   (prints every violation, exits 1 if any)
set -euo pipefail
tests=0
if [ "${1:-}" = --tests ]; then
  tests=1
  shift
fi
root=${1:?usage: check-tool-includes.sh [--tests] DIR}
root=${root%/}
bad=0
checked=0
while IFS= read -r -d '' f; do
  rel=${f#"$root"/}
  top=${rel%%/*}
  if [ "$top" = lib ]; then
    rest=${rel#lib/}
    folder="lib/${rest%%/*}"
  else
    folder=$top
  fi
  checked=$((checked + 1))
  while IFS=: read -r line inc; do
    target=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"tools\/([^"]*)".*/\1/' <<<"$inc")
    ok=0
    if [ "$tests" = 1 ]; then
      [[ $target == common/* || $target == lib/* || $target == hpe/commands.h || $target == "$top"/* ]] && ok=1
      why="tests/$top/ may include tools/common/, tools/lib/, tools/hpe/commands.h and tools/$top/"
    else
      case "$folder" in
        common) [[ $target == common/* ]] && ok=1
                why="tools/common/ may include tools/common/ only" ;;
        hpe) [[ $target == hpe/* ]] && ok=1
             why="tools/hpe/ may include tools/hpe/ only" ;;
        lib/*) [[ $target == common/* || $target == lib/* ]] && ok=1
               why="a library folder may include tools/common/ and tools/lib/ only" ;;
        *) [[ $target == "$folder"/* || $target == common/* || $target == lib/* || $target == hpe/commands.h ]] && ok=1
           why="a subcommand folder may not include another subcommand's: move what two subcommands share into tools/common/ or tools/lib/<name>/" ;;
      esac
    fi
    if [ "$ok" = 0 ]; then
      echo "$(basename "$root")/$rel:$line: includes \"tools/$target\" ($why)"
      bad=1
    fi
  done < <(grep -nE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"tools/' "$f" || true)
done < <(find "$root" -mindepth 1 -type d -name tool_include_violations -prune -o -type f \( -name '*.h' -o -name '*.hpp' -o -name '*.cpp' -o -name '*.cc' \) -print0)
if [ "$bad" != 0 ]; then
  exit 1
fi
echo "tool includes: ok ($checked files under $(basename "$root")/)"
