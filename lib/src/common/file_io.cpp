// The library's file I/O (file_io.h): afm_support's, its failures as
// Error(AFM_EIO) so that they reach the C API as that code.
#include "common/file_io.h"

#include "afm_support/file_io.h"
#include "common/internal.h"

namespace afm {
namespace io {

void write_file_atomic(const std::string &path, const std::string &bytes) {
    try {
        afm_support::write_file_atomic(path, bytes);
    } catch (const afm_support::FileError &e) {
        throw Error(AFM_EIO, e.what());
    }
}

std::string read_file(const std::string &path) {
    try {
        return afm_support::read_file(path);
    } catch (const afm_support::FileError &e) {
        throw Error(AFM_EIO, e.what());
    }
}

} // namespace io
} // namespace afm
