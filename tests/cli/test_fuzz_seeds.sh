#!/usr/bin/env bash
# Every fuzz harness replayed over its seeds, without mutation: the inputs in
# tests/fuzz/seeds/NAME/ (the valid messages and files each harness starts
# from, and every crash a fuzzer has found, named crash-*) run through
# $AFM_BUILD/tests/fuzz/replay_NAME (tests/fuzz/fuzz.mk), so a regression
# fails here on every run instead of by chance in `make fuzz`. Under SAN=1
# the replays run with ASan and UBSan, as the fuzzers do.
set -u
cd "$(dirname "$0")/../.."
AFM_BUILD=${AFM_BUILD:-build}
fail() { echo "FAIL: $*"; exit 1; }
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

# In a git checkout, every seed is committed: a seed only this machine has
# (as .gitignore once made of every crash-*) protects no one else.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  stray=$(git ls-files --others -- tests/fuzz/seeds)
  [ -z "$stray" ] || fail "seeds not committed (git add them): $stray"
fi

n=0
for src in tests/fuzz/fuzz_*.cpp; do
  name=$(basename "$src" .cpp); name=${name#fuzz_}
  bin=$AFM_BUILD/tests/fuzz/replay_$name
  seeds=tests/fuzz/seeds/$name
  [ -x "$bin" ] || fail "$bin was not built"
  [ -d "$seeds" ] && [ -n "$(ls -A "$seeds")" ] || fail "harness $name has no seeds in $seeds"
  "$bin" --help | grep '^usage:' >/dev/null || fail "$bin --help prints no usage"
  echo "== $name: $(ls "$seeds" | wc -l) seeds"
  out=$("$bin" "$seeds" 2>&1)
  rc=$?
  [ $rc -eq 0 ] || { echo "$out" | tail -n 30; fail "replay_$name failed (exit $rc) on a seed of $seeds"; }
  echo "$out" | tail -n 1
  n=$((n + 1))
done
[ $n -gt 0 ] || fail "no harness found"

# An input the replay cannot read fails it, rather than counting as passed.
"$AFM_BUILD/tests/fuzz/replay_cloud" tests/fuzz/seeds/no-such-seed 2>/dev/null && fail "a missing input passed"
echo "ok: $n harnesses replayed"
