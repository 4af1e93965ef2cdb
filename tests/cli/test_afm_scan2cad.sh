#!/usr/bin/env bash
# afm-scan2cad: --help, bad usage, a bad annotation, and — when the shared
# ScanNet data is present — that the committed labels
# data/labels/scannet-scene0470_00.labels.json are exactly what the tool
# and afm-label make from it, with every region giving positive poses.
set -eu
cd "$(dirname "$0")/../.."
build=${AFM_BUILD:-build}
data=${AFM_SHARED_DATA:-../shared/data}
bin=$build/bin/afm-scan2cad
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

"$bin" --help | grep "usage: afm-scan2cad" >/dev/null
"$bin" --help | grep -- "--annotation" >/dev/null
set +e
"$bin" >/dev/null 2>&1; [ $? -eq 2 ] || { echo "no --out or --report should exit 2"; exit 1; }
"$bin" --report extra >/dev/null 2>&1; [ $? -eq 2 ] || { echo "a stray argument should exit 2"; exit 1; }
"$bin" --bogus >/dev/null 2>&1; [ $? -eq 2 ] || { echo "an unknown flag should exit 2"; exit 1; }
set -e

scene=$data/scannet-scene0470_00
mesh=$scene/scene0470_00_vh_clean_2.labels.ply
if [ ! -f "$mesh" ] || [ ! -f "$scene/example_annotation.json" ]; then
  echo "ScanNet scene0470_00 absent under $data: skipped"
  exit 77
fi

# A bad annotation is refused naming the file and the place.
printf '[{"trs": {"translation": [0, 0, 0], "rotation": [1, 0, 0], "scale": [1, 1, 1]}, "aligned_models": []}]' \
  > "$tmp/bad.json"
set +e
msg=$("$bin" --mesh "$mesh" --annotation "$tmp/bad.json" --report 2>&1); rc=$?
set -e
[ $rc -eq 1 ] || { echo "bad annotation should exit 1, got $rc"; exit 1; }
echo "$msg" | grep -q "bad.json: \$\[0\].trs.rotation" || { echo "error should name file and field: $msg"; exit 1; }
echo '{"trs": ' > "$tmp/trunc.json"
set +e
msg=$("$bin" --mesh "$mesh" --annotation "$tmp/trunc.json" --report 2>&1); rc=$?
set -e
[ $rc -eq 1 ] && echo "$msg" | grep -q "trunc.json: not valid JSON" || { echo "truncated JSON: $rc $msg"; exit 1; }
# An unlabelled mesh is refused too.
set +e
msg=$("$bin" --mesh "$scene/scene0470_00_vh_clean_2.ply" --annotation "$scene/example_annotation.json" --report 2>&1)
rc=$?
set -e
[ $rc -eq 1 ] && echo "$msg" | grep -q 'no per-vertex "label"' || { echo "unlabelled mesh: $rc $msg"; exit 1; }

# Re-derive the committed labels: the regions from the tool, the poses from
# afm-label. Only the "scene" line may differ (it records the scan path
# as given, which depends on where the data directory is).
"$bin" --mesh "$mesh" --report --out "$tmp/regions.json" > "$tmp/report.txt" 2>/dev/null
grep -q "chair front = CAD axis" "$tmp/report.txt"
"$build/bin/afm-label" --labels "$tmp/regions.json" --out "$tmp/labels.json" \
  "$scene/scene0470_00_vh_clean_2.ply" > "$tmp/expand.txt" 2>/dev/null
committed=data/labels/scannet-scene0470_00.labels.json
if ! diff <(grep -v '^  "scene":' "$committed") <(grep -v '^  "scene":' "$tmp/labels.json") > "$tmp/diff.txt"; then
  echo "the committed labels differ from what the tools make now (see data/README.md to remake them):"
  head -n 20 "$tmp/diff.txt"
  exit 1
fi

# Every region must give positive poses, each by itself. (The label file
# has one region per block starting with {"affordance"; no jq needed.)
regions=$(grep -c '{"affordance":' "$tmp/labels.json")
[ "$regions" -ge 1 ] || { echo "no region labels derived"; exit 1; }
positive=$(awk '$1 == "sitting-working" { print $3 }' "$tmp/expand.txt")
for i in $(seq 1 "$regions"); do
  awk -v want="$i" 'BEGIN { print "{\"format\": \"afm-labels\", \"version\": 1, \"regions\": [" }
    /\{"affordance":/ { k++ } /^  \],?$/ { k = 0 }
    k == want { line = $0; if (line ~ /\}\},$/) sub(/,$/, "", line); print line }
    END { print "]}" }' "$tmp/regions.json" > "$tmp/one.json"
  n=$("$build/bin/afm-label" --labels "$tmp/one.json" "$scene/scene0470_00_vh_clean_2.ply" 2>/dev/null \
      | awk '$1 == "sitting-working" { print $3 }')
  [ "${n:-0}" -ge 1 ] || { echo "region $i of $regions gives no positive pose: $(grep -o '"source": "[^"]*"' "$tmp/one.json")"; exit 1; }
done
echo "afm-scan2cad: $regions region labels, $positive positive poses, committed file up to date"
