// Whole-file reads and atomic writes for every part of the library that
// reads or writes a file of its own: afm_support/file_io.h, throwing the
// library's Error.
#ifndef AFM_SRC_COMMON_FILE_IO_H
#define AFM_SRC_COMMON_FILE_IO_H

#include <string>

namespace afm {
namespace io {

// Writes bytes to path atomically: a temporary file beside it, fsync,
// rename, fsync of the directory. Readers see the old file or the new one,
// never a torn one. Throws Error(AFM_EIO) naming the path and the reason.
void write_file_atomic(const std::string &path, const std::string &bytes);

// Reads a whole file; throws Error(AFM_EIO) naming the path.
std::string read_file(const std::string &path);

} // namespace io
} // namespace afm

#endif
