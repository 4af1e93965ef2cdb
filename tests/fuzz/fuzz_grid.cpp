// libFuzzer harness for the map's grid files (afm_map_grid_parse). Inputs go
// in twice: as a whole file, and as a body behind a correct header, so that
// the checksum does not hide the metadata and size checks from the fuzzer.
// A parsed grid must be well formed.
#include "afm/map.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

uint64_t fnv1a64(const uint8_t *p, size_t n) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

void check(const char *bytes, size_t size) {
    char name[64];
    afm_grid_t g[AFM_MAP_LAYER_COUNT];
    if (afm_map_grid_parse(bytes, size, "fuzz", name, g) != AFM_OK)
        return;
    for (auto &k : g) {
        if (afm_grid_check(&k) != AFM_OK)
            std::abort();
        afm_grid_free(&k);
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    check(reinterpret_cast<const char *>(data), size);
    char head[64];
    std::snprintf(head, sizeof head, "afm-grid 1\nfnv1a64 %016llx\n",
                  static_cast<unsigned long long>(fnv1a64(data, size)));
    std::string file = head;
    file.append(reinterpret_cast<const char *>(data), size);
    check(file.data(), file.size());
    return 0;
}
