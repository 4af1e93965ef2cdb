// The social cost of the named affordances of an affordance map (§7.4:
// sitting-working in offices).
#include "afm/plan.h"

#include "common/internal.h"

#include <cstring>
#include <vector>

extern "C" int afm_plan_social_from_map(const afm_map_t *map, const char *const *names, size_t n_names, int combine,
                                        double scale, const afm_grid_t *geometry, afm_grid_t *out) {
    int rc = afm::guard([&] {
        if (!map)
            afm::fail(AFM_EINVAL, "afm_plan_social_from_map: map is NULL");
        static const char *const kDefault[] = {"sitting-working"};
        if (!names || n_names == 0) {
            names = kDefault;
            n_names = 1;
        }
        std::vector<afm_grid_t> layers(n_names);
        const size_t count = afm_map_count(map);
        for (size_t i = 0; i < n_names; ++i) {
            if (!names[i])
                afm::fail(AFM_EINVAL, "afm_plan_social_from_map: name %zu is NULL", i);
            size_t a = 0;
            while (a < count && std::strcmp(afm_map_name(map, a), names[i]) != 0)
                ++a;
            if (a == count)
                afm::fail(AFM_ENOTFOUND, "afm_plan_social_from_map: the map has no affordance '%s'", names[i]);
            if (afm_map_layer(map, a, AFM_MAP_LIKELIHOOD, &layers[i]) != AFM_OK)
                afm::fail(AFM_EINVAL, "afm_plan_social_from_map: %s", afm_error_detail());
        }
        int r = afm_plan_social_cost(layers.data(), n_names, combine, scale, geometry, out);
        if (r != AFM_OK)
            afm::fail(r, "%s", afm_error_detail());
    });
    return rc;
}
