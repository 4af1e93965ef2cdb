// afm_scene_builder_*: scenes of a changing cloud, each afm_scene_create's
// bits, with the PCA normals of the last build kept (scene_impl.h, PcaMemo).
#include "scene/scene_impl.h"

#include "common/internal.h"
#include "io/cloud_impl.h"

#include <new>

using afm::fail;

struct afm_scene_builder {
    afm_scene_params_t params{};
    afm::scene::PcaMemo memo;
};

extern "C" {

afm_scene_builder_t *afm_scene_builder_create(const afm_scene_params_t *params) {
    afm_scene_builder_t *b = new (std::nothrow) afm_scene_builder;
    if (!b)
        return nullptr;
    if (params)
        b->params = *params;
    else
        afm_scene_params_default(&b->params);
    return b;
}

afm_scene_t *afm_scene_builder_build(afm_scene_builder_t *b, const afm_cloud_t *cloud) {
    return afm::guard_ptr<afm_scene_t>([&]() -> afm_scene_t * {
        if (!b || !cloud)
            fail(AFM_EINVAL, "afm_scene_builder_build: NULL argument");
        return afm::scene::create_scene(*cloud, b->params, &b->memo);
    });
}

void afm_scene_builder_counts(const afm_scene_builder_t *b, size_t *computed, size_t *reused) {
    if (computed)
        *computed = b ? b->memo.computed : 0;
    if (reused)
        *reused = b ? b->memo.reused : 0;
}

void afm_scene_builder_destroy(afm_scene_builder_t *b) { delete b; }

} // extern "C"
