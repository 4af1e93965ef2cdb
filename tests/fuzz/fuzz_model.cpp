// libFuzzer harness for the model file parser (afm_model_parse). Inputs go in
// twice: as a whole file, and as a body behind a correct header, so that the
// checksum does not hide the JSON validation from the fuzzer. A parsed model
// must hold only affordances afm_model_add accepts.
#include "afm/model.h"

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
    afm_model_t *m = nullptr;
    if (afm_model_parse(bytes, size, "fuzz", &m) != AFM_OK)
        return;
    afm_model_t *copy = afm_model_create();
    for (size_t i = 0; i < afm_model_count(m); ++i) {
        afm_model_affordance_t a;
        if (afm_model_get(m, i, &a) != AFM_OK || afm_model_add(copy, &a) != AFM_OK)
            std::abort();
    }
    afm_model_destroy(copy);
    afm_model_destroy(m);
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    check(reinterpret_cast<const char *>(data), size);
    char head[64];
    std::snprintf(head, sizeof head, "afm-model 1\nfnv1a64 %016llx\n",
                  static_cast<unsigned long long>(fnv1a64(data, size)));
    std::string file = head;
    file.append(reinterpret_cast<const char *>(data), size);
    check(file.data(), file.size());
    return 0;
}
