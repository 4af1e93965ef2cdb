// Room directories as the tools take them: the scans of one real room sit
// in one parent directory (afm-eval --group-by-parent, afm-test
// --loo-threshold).
#ifndef AFM_TOOLS_COMMON_ROOM_DIRS_H
#define AFM_TOOLS_COMMON_ROOM_DIRS_H

#include <string>

namespace afm_tools {

// The parent directory of dir ("." for a bare name); trailing slashes
// do not count.
inline std::string parent_of(const std::string &dir) {
    std::string d = dir;
    while (d.size() > 1 && d.back() == '/')
        d.pop_back();
    const size_t k = d.find_last_of('/');
    return k == std::string::npos ? "." : d.substr(0, k);
}

} // namespace afm_tools

#endif
