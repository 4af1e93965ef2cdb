// The rectangles afm_map_update_columns rescores (map_impl.h).
#include "map/map_impl.h"

#include <algorithm>

namespace afm {
namespace map {

std::vector<ColumnRect> dirty_rects(const uint8_t *mask, int nx, int ny, int reach, int tile) {
    std::vector<ColumnRect> out;
    if (nx <= 0 || ny <= 0 || tile <= 0)
        return out;
    const int tx = (nx + tile - 1) / tile, ty = (ny + tile - 1) / tile;
    // A tile is dirty when a marked column lies within reach of any of its
    // columns: mark the tiles that the column's (2·reach + 1)² square meets.
    std::vector<uint8_t> dirty(static_cast<size_t>(tx) * static_cast<size_t>(ty), 0);
    for (int y = 0; y < ny; ++y)
        for (int x = 0; x < nx; ++x) {
            if (!mask[static_cast<size_t>(y) * static_cast<size_t>(nx) + static_cast<size_t>(x)])
                continue;
            const int a0 = std::max(0, x - reach) / tile, a1 = std::min(nx - 1, x + reach) / tile;
            const int b0 = std::max(0, y - reach) / tile, b1 = std::min(ny - 1, y + reach) / tile;
            for (int b = b0; b <= b1; ++b)
                std::fill(dirty.begin() + static_cast<long>(b) * tx + a0, dirty.begin() + static_cast<long>(b) * tx + a1 + 1,
                          uint8_t(1));
        }
    // Runs of dirty tiles per tile row; a run that repeats exactly in the
    // next row grows downwards instead of starting a rectangle of its own.
    struct Run {
        int a0, a1, b0;
    };
    std::vector<Run> open, next;
    auto close = [&](const Run &r, int b1) {
        out.push_back({r.a0 * tile, r.b0 * tile, std::min(nx, (r.a1 + 1) * tile) - 1, std::min(ny, b1 * tile) - 1});
    };
    for (int b = 0; b <= ty; ++b) {
        next.clear();
        if (b < ty)
            for (int a = 0; a < tx;) {
                if (!dirty[static_cast<size_t>(b) * tx + a]) {
                    ++a;
                    continue;
                }
                int e = a;
                while (e + 1 < tx && dirty[static_cast<size_t>(b) * tx + e + 1])
                    ++e;
                next.push_back({a, e, b});
                a = e + 1;
            }
        // Both lists are sorted by a0: merge them.
        size_t i = 0, j = 0;
        while (i < open.size() || j < next.size()) {
            if (j == next.size() || (i < open.size() && open[i].a0 < next[j].a0)) {
                close(open[i++], b);
            } else if (i == open.size() || next[j].a0 < open[i].a0) {
                ++j;
            } else {
                if (open[i].a1 == next[j].a1)
                    next[j].b0 = open[i].b0; // the same run: grow the rectangle
                else
                    close(open[i], b);
                ++i, ++j;
            }
        }
        open.swap(next);
    }
    return out;
}

} // namespace map
} // namespace afm
