#!/usr/bin/env bash
# The LCM messages (lcmtypes/): every .lcm follows the wire rules; every
# binding exists (C, C++, Python, and a class per type in the Java jar);
# each generated header compiles on its own; the Python binding decodes the
# C++ encodings and re-encodes them byte for byte (plus a memq:// round trip
# when `import lcm` works); lcm-spy's own type database and viewer decode
# and paint every type (headless); scripts/afm-lcm-spy starts on Java 17.
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
build=${AFM_BUILD:-build}
gen=$build/lcmtypes
jar=$gen/afm_lcmtypes.jar
lcm_jar=/usr/share/java/lcm.jar
chart_jar=/usr/share/java/jchart2d.jar
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

types=()
for f in lcmtypes/*.lcm; do types+=("$(basename "$f" .lcm)"); done
[ ${#types[@]} -ge 9 ] || { echo "expected at least 9 types, found ${#types[@]}"; exit 1; }

# --- the wire rules of ../shared/STYLE.md, on the sources -------------------
for t in "${types[@]}"; do
  f=lcmtypes/$t.lcm
  grep -q '^package afm;$' "$f" || { echo "$f: no 'package afm;'"; exit 1; }
  n=$(grep -cE '^struct ' "$f")
  [ "$n" -eq 1 ] || { echo "$f: $n structs, expected one"; exit 1; }
  grep -qE "^struct $t\$" "$f" || { echo "$f: the struct must be named $t"; exit 1; }
  first=$(awk '/^struct /{s=1; next} s && /^[[:space:]]*(int|float|double|string|byte|boolean)/{print; exit}' "$f" | tr -s ' ')
  [ "$first" = " int64_t utime;" ] || { echo "$f: first field must be 'int64_t utime;', is '$first'"; exit 1; }
  grep -q "never changed" "$f" || { echo "$f: header must say the type is never changed once logged"; exit 1; }
  grep -q "^// Channel" "$f" || { echo "$f: header must name its channel"; exit 1; }
done

# --- every binding of every type --------------------------------------------
for t in "${types[@]}"; do
  for g in "$gen/c/lcmtypes/afm_$t.h" "$gen/c/lcmtypes/afm_$t.c" "$gen/cpp/lcmtypes/afm/$t.hpp" "$gen/python/afm/$t.py"; do
    [ -s "$g" ] || { echo "missing binding $g"; exit 1; }
  done
done
[ -s "$build/lib/libafm_lcmtypes.a" ] || { echo "missing $build/lib/libafm_lcmtypes.a"; exit 1; }
[ -s "$jar" ] || { echo "missing $jar"; exit 1; }
jar tf "$jar" > "$tmp/jar.txt"
for t in "${types[@]}"; do
  grep -qx "afm/$t.class" "$tmp/jar.txt" || { echo "$jar has no afm/$t.class"; exit 1; }
done
javap -cp "$lcm_jar:$jar" afm.plan_reply_t > "$tmp/javap.txt"
grep -q "static final long LCM_FINGERPRINT" "$tmp/javap.txt" || { echo "afm.plan_reply_t has no LCM_FINGERPRINT"; exit 1; }
grep -q "static final int STATUS_OK" "$tmp/javap.txt" || { echo "afm.plan_reply_t has no STATUS_OK"; exit 1; }
for t in "${types[@]}"; do nm -C "$build/lib/libafm_lcmtypes.a" | grep -q " T afm_${t}_decode$" || { echo "libafm_lcmtypes.a lacks afm_${t}_decode"; exit 1; }; done
echo "bindings: ${#types[@]} types in C, C++, Python and Java"

# --- each header compiles alone, warnings as errors ---------------------------
lcm_cflags=$(pkg-config --cflags lcm)
for t in "${types[@]}"; do
  printf '#include <lcmtypes/afm/%s.hpp>\nint main() { afm::%s m; return m.getEncodedSize() > 0 ? 0 : 1; }\n' "$t" "$t" > "$tmp/cpp_$t.cpp"
  g++ -std=c++17 -Wall -Wextra -Werror -pedantic -fsyntax-only -I"$gen/cpp" $lcm_cflags "$tmp/cpp_$t.cpp"
  printf '#include <lcmtypes/afm_%s.h>\nint main(void) { afm_%s m = {0}; return afm_%s_encoded_size(&m) > 0 ? 0 : 1; }\n' "$t" "$t" "$t" > "$tmp/c_$t.c"
  gcc -std=c11 -Wall -Wextra -Werror -fsyntax-only -I"$gen/c" $lcm_cflags "$tmp/c_$t.c"
done
printf '#include <lcmtypes/afm.hpp>\n#include <lcmtypes/afm.h>\nint main() { return 0; }\n' > "$tmp/all.cpp"
g++ -std=c++17 -Wall -Wextra -Werror -fsyntax-only -I"$gen/cpp" -I"$gen/c" $lcm_cflags "$tmp/all.cpp"
echo "headers: every C and C++ header compiles alone"

# --- the C++ encodings, decoded elsewhere -----------------------------------
mkdir "$tmp/samples"
"$build/tests/afm-lcmtypes-samples" "$tmp/samples"
for t in "${types[@]}"; do [ -s "$tmp/samples/afm.$t.bin" ] || { echo "no sample for $t"; exit 1; }; done

py=${AFM_PYTHON:-python3}
if command -v "$py" >/dev/null 2>&1; then
  PYTHONPATH="$gen/python${PYTHONPATH:+:$PYTHONPATH}" "$py" tests/lcm/lcmtypes_check.py "$tmp/samples" | tee "$tmp/py.txt"
  [ "$(grep -c '^ok ' "$tmp/py.txt")" -ge ${#types[@]} ] || { echo "python check incomplete"; exit 1; }
else
  echo "no $py: Python binding not checked"
fi

# lcm-spy's type database and viewer, without a display.
[ -f "$chart_jar" ] || { echo "$chart_jar missing: make deps installs libjchart2d-java"; exit 1; }
javac -cp "$lcm_jar:$chart_jar:$jar" -d "$tmp/java" tests/lcm/SpyCheck.java
java -Djava.awt.headless=true -cp "$lcm_jar:$chart_jar:$jar:$tmp/java" SpyCheck 1700000000000000 "$tmp"/samples/*.bin \
  | tee "$tmp/spy.txt"
grep -q "^Found ${#types[@]} LCM types" "$tmp/spy.txt" || { echo "lcm-spy's database did not find ${#types[@]} types"; exit 1; }
[ "$(grep -c '^ok afm\.' "$tmp/spy.txt")" -eq ${#types[@]} ] || { echo "lcm-spy viewer check incomplete"; exit 1; }

# --- the spy wrapper ----------------------------------------------------------
spy=scripts/afm-lcm-spy
AFM_BUILD=$build "$spy" --help > "$tmp/help.txt" 2>&1 || { cat "$tmp/help.txt"; echo "afm-lcm-spy --help failed"; exit 1; }
grep -q "^usage: afm-lcm-spy" "$tmp/help.txt"
grep -q "^usage: lcm-spy" "$tmp/help.txt" || { cat "$tmp/help.txt"; echo "lcm.spy.Spy did not run"; exit 1; }
# Started for real, headless: it must load every class and find every type,
# and fail only where it opens its window.
set +e
AFM_BUILD=$build AFM_SPY_JAVA_OPTS=-Djava.awt.headless=true timeout 60 "$spy" --lcm-url memq:// > "$tmp/start.txt" 2>&1
rc=$?
set -e
cat "$tmp/start.txt"
[ $rc -ne 124 ] || { echo "afm-lcm-spy hung"; exit 1; }
grep -q "^Found ${#types[@]} LCM types" "$tmp/start.txt" || { echo "afm-lcm-spy did not find the ${#types[@]} afm types"; exit 1; }
if grep -qE "NoClassDefFoundError|ClassNotFoundException|ClassDiscoverer|Unrecognized option|Could not create the Java" "$tmp/start.txt"; then
  echo "afm-lcm-spy failed to load classes or to start the JVM"; exit 1
fi
grep -q "java.awt.HeadlessException" "$tmp/start.txt" || { echo "expected the spy to stop only for lack of a display"; exit 1; }
AFM_BUILD=$build "$spy" --jar /nonexistent.jar >/dev/null 2>&1 && { echo "--jar with a missing file should fail"; exit 1; }
echo "afm-lcm-spy: starts on Java 17 with ${#types[@]} afm types; stops only for want of a display"
