// Collects the points a reader decodes and applies the rules every format
// shares: non-finite points are skipped, normals are made unit length, the
// max_points limit holds, and an empty result is AFM_EEMPTY. Per-point labels
// travel with their points through every skip.
#ifndef AFM_SRC_IO_POINT_BUILDER_H
#define AFM_SRC_IO_POINT_BUILDER_H

#include "common/internal.h"
#include "io/cloud_impl.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace afm {
namespace io {

// A label as stored in a file, checked: labels are uint32 in afm, so a
// negative or too large integer is refused rather than wrapped, and a
// floating-point label (PCD writers that store everything as F) must hold an
// integer exactly. `where` says which point, for the message.
inline uint32_t label_from_int(int64_t v, const std::string &name, const char *where) {
    if (v < 0 || v > static_cast<int64_t>(UINT32_MAX))
        fail(AFM_EUNSUPPORTED, "%s: %s: label %lld is outside [0, 2^32 - 1]", name.c_str(), where,
             static_cast<long long>(v));
    return static_cast<uint32_t>(v);
}

inline uint32_t label_from_real(double v, const std::string &name, const char *where) {
    if (!(v >= 0 && v <= static_cast<double>(UINT32_MAX)) || v != std::floor(v))
        fail(AFM_EFORMAT, "%s: %s: label %g is not an integer in [0, 2^32 - 1]", name.c_str(), where, v);
    return static_cast<uint32_t>(v);
}

class PointBuilder {
  public:
    PointBuilder(const std::string &name, const afm_load_params_t &p, bool with_normals, bool with_labels = false)
        : name_(name), max_points_(p.max_points), with_normals_(with_normals), with_labels_(with_labels) {}

    // Reserves room for n points; callers pass a count already checked
    // against the bytes present, so a lying header cannot force a huge
    // allocation.
    void reserve(uint64_t n) {
        if (n > max_points_)
            n = max_points_;
        xyz_.reserve(static_cast<size_t>(n) * 3);
        if (with_normals_)
            normals_.reserve(static_cast<size_t>(n) * 3);
        if (with_labels_)
            labels_.reserve(static_cast<size_t>(n));
    }

    // Adds a point (and its normal when the builder has normals). A point
    // with a non-finite coordinate is dropped; a point whose normal is not
    // finite or has zero length keeps a zero normal for now and is dropped
    // in finish() unless no point has a usable normal. label is kept when
    // the builder has labels.
    void add(double x, double y, double z, double nx = 0, double ny = 0, double nz = 0, uint32_t label = 0) {
        float fx = static_cast<float>(x), fy = static_cast<float>(y), fz = static_cast<float>(z);
        if (!std::isfinite(fx) || !std::isfinite(fy) || !std::isfinite(fz)) {
            ++skipped_;
            return;
        }
        if (xyz_.size() / 3 >= max_points_)
            fail(AFM_ERANGE, "%s: more than max_points = %llu points", name_.c_str(),
                 static_cast<unsigned long long>(max_points_));
        xyz_.push_back(fx);
        xyz_.push_back(fy);
        xyz_.push_back(fz);
        if (with_labels_)
            labels_.push_back(label);
        if (!with_normals_)
            return;
        double len = std::sqrt(nx * nx + ny * ny + nz * nz);
        if (!std::isfinite(len) || len < 1e-12) {
            nx = ny = nz = 0;
            ++bad_normals_;
        } else if (std::fabs(len - 1.0) > 1e-6) {
            // Renormalise only when needed: an already-unit float normal must
            // survive a save/load round trip bit for bit.
            nx /= len, ny /= len, nz /= len;
        }
        normals_.push_back(static_cast<float>(nx));
        normals_.push_back(static_cast<float>(ny));
        normals_.push_back(static_cast<float>(nz));
    }

    // Moves the points into out (untouched on failure).
    void finish(afm_cloud &out) {
        size_t n = xyz_.size() / 3;
        if (with_normals_ && bad_normals_ == n) {
            normals_.clear(); // the file's normal fields carry no data
        } else if (with_normals_ && bad_normals_ > 0) {
            size_t k = 0;
            for (size_t i = 0; i < n; ++i) {
                const float *nv = &normals_[3 * i];
                if (nv[0] == 0 && nv[1] == 0 && nv[2] == 0)
                    continue;
                for (int j = 0; j < 3; ++j) {
                    xyz_[3 * k + j] = xyz_[3 * i + j];
                    normals_[3 * k + j] = normals_[3 * i + j];
                }
                if (with_labels_)
                    labels_[k] = labels_[i];
                ++k;
            }
            xyz_.resize(3 * k);
            normals_.resize(3 * k);
            if (with_labels_)
                labels_.resize(k);
            skipped_ += n - k;
            log(AFM_LOG_WARN, "%s: skipped %zu points whose normal is not finite or zero", name_.c_str(), n - k);
        }
        if (xyz_.empty())
            fail(AFM_EEMPTY, "%s: no finite points (%zu skipped)", name_.c_str(), skipped_);
        if (skipped_ > 0)
            log(AFM_LOG_DEBUG, "%s: skipped %zu non-finite points", name_.c_str(), skipped_);
        // Give back what skipped points reserved, but only when it is worth
        // a copy (an organised PCD can be mostly NaN).
        if (xyz_.capacity() > xyz_.size() + xyz_.size() / 4) {
            xyz_.shrink_to_fit();
            normals_.shrink_to_fit();
            labels_.shrink_to_fit();
        }
        out.xyz.swap(xyz_);
        out.normals.swap(normals_);
        out.labels.swap(labels_);
    }

  private:
    const std::string &name_;
    uint64_t max_points_;
    bool with_normals_, with_labels_;
    std::vector<float> xyz_, normals_;
    std::vector<uint32_t> labels_;
    size_t skipped_ = 0, bad_normals_ = 0;
};

} // namespace io
} // namespace afm

#endif
