// Whole-file reads and atomic writes, for the library (every file it reads
// or writes of its own: models, labels, maps, pictures, templates, clouds)
// and for afmd's snapshots: one home, with no dependency beyond POSIX.
#ifndef AFM_SUPPORT_FILE_IO_H
#define AFM_SUPPORT_FILE_IO_H

#include <stdexcept>
#include <string>

namespace afm_support {

// What the functions below throw: the message names the path and the
// reason ("room.ply: cannot open: No such file or directory").
class FileError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// Writes bytes to path atomically: a temporary file beside it
// (path.tmp.PID.N), fsync, rename, fsync of the directory. Readers see the
// old file or the new one, never a torn one. Throws FileError.
void write_file_atomic(const std::string &path, const std::string &bytes);

// Reads a whole file; throws FileError.
std::string read_file(const std::string &path);

} // namespace afm_support

#endif
