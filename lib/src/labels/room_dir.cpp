// A labelled room directory (afm_labels_load_room): the layout afm-synth
// writes and the training and evaluation tools read.
#include "afm/labels.h"

#include "common/internal.h"

#include <string>
#include <sys/stat.h>

using afm::fail;

extern "C" {

int afm_labels_load_room(const char *dir, const afm_scene_params_t *params, afm_scene_t **scene,
                         afm_labels_t **labels) {
    return afm::guard([&] {
        if (!dir || !scene || !labels)
            fail(AFM_EINVAL, "afm_labels_load_room: NULL argument");
        std::string path = std::string(dir) + "/room.ply";
        struct stat st;
        if (stat(path.c_str(), &st) != 0) {
            path = std::string(dir) + "/room.pcd";
            if (stat(path.c_str(), &st) != 0)
                fail(AFM_EIO, "%s: holds neither room.ply nor room.pcd", dir);
        }
        afm_cloud_t *cloud = nullptr;
        int rc = afm_cloud_load(path.c_str(), AFM_FORMAT_AUTO, nullptr, &cloud);
        if (rc != AFM_OK)
            fail(rc, "%s", afm_error_detail());
        afm_scene_t *s = afm_scene_create(cloud, params);
        afm_cloud_destroy(cloud);
        if (!s)
            fail(AFM_EINVAL, "%s: %s", path.c_str(), afm_error_detail());
        afm_labels_t *l = nullptr;
        rc = afm_labels_load((std::string(dir) + "/labels.json").c_str(), &l);
        if (rc != AFM_OK) {
            afm_scene_destroy(s);
            fail(rc, "%s", afm_error_detail());
        }
        *scene = s;
        *labels = l;
    });
}

} // extern "C"
