#!/usr/bin/env bash
# Shows that a change leaves medialhex's outputs as they were: `snapshot` runs `medialhex run`
# on every built-in model and every shipped model file and writes a digest of every output file;
# `diff` compares two digests and names the files that differ.
#
#   bash scripts/compare-outputs.sh snapshot BINARY DIR [JOBS]   # runs into DIR/runs, writes DIR/digest.txt
#   bash scripts/compare-outputs.sh diff DIR_A DIR_B             # exit 0 when the digests agree
#
# report.json is compared without its keys that measure time (`time`, and `seconds` in each
# `routes` entry) and without `routes` itself when one side has none; blocks.step without its
# header's time stamp. Each model's exit code and error line are part of the digest.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"

models() {
  "$1" models | sed -n 's/^\(builtin:[a-z_]*\).*/\1/p'
  # parametrised variants the tests use
  printf '%s\n' builtin:long_prism:n=5 builtin:short_prism:n=5 builtin:long_prism:n=6 builtin:short_prism:n=6 \
    builtin:plate_holes:holes=1
  # relative to the repository, so that snapshots of two checkouts compare
  (cd "$here" && find models/hexme models/extra -type f \( -name '*.step' -o -name '*.brep' \) | sort)
}

normalise_report() {
  python3 - "$1" "$2" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
r.pop("time", None)
if sys.argv[2] == "no-routes":
    r.pop("routes", None)
else:
    for a in r.get("routes", []):
        a.pop("seconds", None)
print(json.dumps(r, indent=1, sort_keys=True))
PY
}

run_one() {  # BINARY DIR MODEL
  local bin="$1" dir="$2" model="$3" name
  name="$(basename "$model" | tr ':=,' '___')"
  local out="$dir/runs/$name"
  set +e
  timeout 900 "$bin" run "$model" -o "$out" -q 2> "$dir/runs/$name.stderr"
  echo "exit $?" >> "$dir/runs/$name.stderr"
  set -e
}

snapshot() {
  local bin dir jobs
  bin="$(realpath "$1")"; dir="$(realpath -m "$2")"; jobs="${3:-2}"
  rm -rf "$dir/runs"; mkdir -p "$dir/runs"
  export -f run_one
  models "$bin" | (cd "$here" && xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ "$bin" "$dir" {})
  digest "$dir" > "$dir/digest.txt"
  echo "compare-outputs: $(grep -c . "$dir/digest.txt") files digested into $dir/digest.txt"
}

digest() {  # DIR: one line per file, "run/file sha256"
  local dir="$1" f rel
  (cd "$dir/runs" && find . -type f | sort) | while read -r f; do
    rel="${f#./}"
    case "$rel" in
      */report.json) sum=$(normalise_report "$dir/runs/$rel" keep-routes | sha256sum) ;;
      *.step) sum=$(sed -E "s/^(FILE_NAME\('[^']*',)'[^']*'/\1''/" "$dir/runs/$rel" | sha256sum) ;;
      *) sum=$(sha256sum < "$dir/runs/$rel") ;;
    esac
    echo "$rel ${sum%% *}"
  done
}

differ() {
  local a="$1" b="$2" status=0 rel
  while read -r rel; do
    case "$rel" in
      */report.json)
        if ! cmp -s <(normalise_report "$a/runs/$rel" no-routes) <(normalise_report "$b/runs/$rel" no-routes); then
          echo "differs: $rel"; status=1
          diff <(normalise_report "$a/runs/$rel" no-routes) <(normalise_report "$b/runs/$rel" no-routes) | head -20 || true
        fi ;;
      *) echo "differs: $rel"; status=1 ;;
    esac
  done < <(diff <(sort "$a/digest.txt") <(sort "$b/digest.txt") | sed -n 's/^[<>] \([^ ]*\) .*/\1/p' | sort -u)
  [ "$status" = 0 ] && echo "compare-outputs: identical ($(grep -c . "$a/digest.txt") files)"
  return "$status"
}

case "${1:-}" in
  snapshot) shift; snapshot "$@" ;;
  diff) shift; differ "$@" ;;
  *) sed -n '2,12p' "$0"; exit 2 ;;
esac
