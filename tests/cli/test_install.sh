#!/usr/bin/env bash
# make install puts headers, libraries, programs and afm.pc under PREFIX, and
# a plain C program builds against the installed library with pkg-config and
# runs (a scene and a map: every private library afm.pc names is needed):
# the public headers are C, not C++.
set -eu
cd "$(dirname "$0")/../.."
if [ "${SAN:-0}" = 1 ]; then echo "skipped under SAN=1 (the sanitized library needs the sanitizer runtime)"; exit 77; fi
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
make --no-print-directory -s install PREFIX="$prefix" BUILD="${AFM_BUILD:-build}" >/dev/null
for f in include/afm/afm.h include/afm/scene.h lib/libafm.a lib/libafm.so lib/pkgconfig/afm.pc; do
  [ -e "$prefix/$f" ] || { echo "missing after install: $f"; exit 1; }
done
ls "$prefix/bin/afm-"* >/dev/null
cat > "$prefix/use.c" <<'C'
#include <afm/afm.h>
#include <stdio.h>
#include <string.h>
int main(void) {
    float xyz[] = {0, 0, 0, 1, 1, 0.5f, 2, 0.5f, 0.2f};
    afm_cloud_t *c = afm_cloud_create(xyz, NULL, 3);
    afm_scene_params_t p;
    afm_scene_params_default(&p);
    afm_scene_t *s = c ? afm_scene_create(c, &p) : NULL;
    afm_scene_info_t info;
    if (!s || afm_scene_info(s, &info) != AFM_OK) { fprintf(stderr, "%s\n", afm_error_detail()); return 1; }
    printf("afm %s: %d x %d x %d voxels\n", afm_version(), info.nx, info.ny, info.nz);
    /* A map, which needs FCL and libccd (afm.pc's private libraries). */
    afm_model_t *m = afm_model_create();
    afm_model_affordance_t a;
    memset(&a, 0, sizeof a);
    static float w[3030];
    if (!m || afm_skeleton_builtin(0, &a.skeleton) != AFM_OK) return 1;
    afm_feature_layout_default(&a.layout);
    a.theta_steps = 4;
    a.z_levels = 1;
    a.weights = w;
    a.threshold = 1.0f;
    a.platt_a = -1;
    afm_map_t *map = NULL;
    afm_map_params_t mp;
    afm_map_params_default(&mp);
    mp.check_collisions = 1;
    if (afm_model_add(m, &a) != AFM_OK || afm_map_infer(m, s, NULL, NULL, &mp, &map) != AFM_OK) {
        fprintf(stderr, "map: %s\n", afm_error_detail());
        return 1;
    }
    printf("map: %s\n", afm_map_name(map, 0));
    afm_map_destroy(map);
    afm_model_destroy(m);
    afm_scene_destroy(s);
    afm_cloud_destroy(c);
    return strcmp(afm_strerror(AFM_EIO), "input/output error") != 0;
}
C
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
gcc -std=c99 -Wall -Wextra -Werror -pedantic "$prefix/use.c" -o "$prefix/use" $(pkg-config --cflags --libs afm)
LD_LIBRARY_PATH="$prefix/lib" "$prefix/use"
# Static linking works too, with the private dependencies afm.pc lists.
gcc -std=c99 -c "$prefix/use.c" -o "$prefix/use.o" $(pkg-config --cflags afm)
g++ "$prefix/use.o" -o "$prefix/use-static" -L"$prefix/lib" -Wl,-Bstatic -lafm -Wl,-Bdynamic $(pkg-config --libs --static afm | sed 's/-L[^ ]*//; s/-lafm//')
"$prefix/use-static"
