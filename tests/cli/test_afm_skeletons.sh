#!/usr/bin/env bash
# afm-skeletons: --help, re-deriving the built-in templates from the real
# CAD-60 data (they must come out bit for bit equal, --check), writing a
# template file the library loads, and clear errors on bad input.
set -u
cd "$(dirname "$0")/../.."
AFM_BUILD=${AFM_BUILD:-build}
AFM_SHARED_DATA=${AFM_SHARED_DATA:-../shared/data}
tool=$AFM_BUILD/bin/afm-skeletons
fail() { echo "FAIL: $*"; exit 1; }

[ -x "$tool" ] || fail "$tool was not built"
"$tool" --help >"${TMPDIR:-/tmp}/afm-sk-help.$$" || fail "--help did not exit 0"
grep -q -- '--print-c' "${TMPDIR:-/tmp}/afm-sk-help.$$" || fail "--help does not list --print-c"
grep -q '^usage: afm-skeletons' "${TMPDIR:-/tmp}/afm-sk-help.$$" || fail "--help prints no usage line"
rm -f "${TMPDIR:-/tmp}/afm-sk-help.$$"
"$tool" --bogus 2>/dev/null && fail "an unknown option was accepted"

tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT

# Bad input: a segment file with a short line must name the file and line.
mkdir "$tmp/bad"
{ for i in 1 2 3 4 5; do echo "1 2 3 0 0 0 0 0 0 0 0 0"; done; echo "1 2 3"; } >"$tmp/bad/a03_writing_on_whiteboard_1_p1.txt"
out=$("$tool" --data "$tmp/bad" 2>&1) && fail "bad input was accepted"
echo "$out" | grep -q "a03_writing_on_whiteboard_1_p1.txt:6: expected 12 numbers" || fail "unclear error: $out"
out=$("$tool" --data "$tmp/missing" 2>&1) && fail "a missing directory was accepted"
echo "$out" | grep -q "missing: cannot open directory" || fail "unclear error: $out"

data=$AFM_SHARED_DATA/cad60
if [ ! -d "$data" ]; then
  echo "skipped: $data is absent (the CAD-60 recordings are needed to re-derive the templates)"
  exit 77
fi
"$tool" --data "$data" --check --out "$tmp/t.txt" 2>"$tmp/log" || { cat "$tmp/log"; fail "derived templates differ from the built-ins"; }
grep -q "purity" "$tmp/log" || fail "no purity reported"
[ "$(grep -c '^template ' "$tmp/t.txt")" -eq 3 ] || fail "the template file does not hold 3 templates"
grep -q '^template sitting-working$' "$tmp/t.txt" || fail "no sitting-working template"
# The C table printed is the one committed, line for line.
"$tool" --data "$data" --print-c 2>/dev/null >"$tmp/table.c" || fail "--print-c failed"
sed -n '/^\/\/ BEGIN GENERATED/,/^\/\/ END GENERATED/p' lib/src/body/builtin_templates.cpp | sed '1d;$d' >"$tmp/committed.c"
diff -u "$tmp/committed.c" "$tmp/table.c" || fail "--print-c output differs from lib/src/body/builtin_templates.cpp"
echo "ok"
