// afm_path_t: freeing.
#include "afm/plan.h"

#include <cstdlib>
#include <cstring>

extern "C" void afm_path_free(afm_path_t *path) {
    if (!path)
        return;
    std::free(path->xy);
    std::memset(path, 0, sizeof *path);
}
