// Whole-file reads and atomic writes (temporary file in the same directory,
// fsync, rename, fsync of the directory), so a crash leaves either the old
// file or the new one at the path, never a torn one.
#include "afm_support/file_io.h"

#include <atomic>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <type_traits>
#include <unistd.h>

namespace afm_support {
namespace {

// Throws FileError with a printf-style message.
[[noreturn]] __attribute__((format(printf, 1, 2))) void fail(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    va_list again;
    va_copy(again, ap);
    const int n = std::vsnprintf(nullptr, 0, fmt, ap);
    va_end(ap);
    std::string out(n > 0 ? static_cast<size_t>(n) : 0, '\0');
    std::vsnprintf(&out[0], out.size() + 1, fmt, again);
    va_end(again);
    throw FileError(out);
}

std::string errno_text(int e) {
    char buf[256];
    // GNU strerror_r returns a pointer that may or may not be buf; the XSI
    // variant returns int. Handle both.
    auto r = strerror_r(e, buf, sizeof buf);
    if constexpr (std::is_same_v<decltype(r), int>)
        return r == 0 ? std::string(buf) : "errno " + std::to_string(e);
    else
        return std::string(r);
}

void close_quietly(int fd) {
    if (fd >= 0)
        ::close(fd);
}

std::string dir_of(const std::string &path) {
    size_t slash = path.find_last_of('/');
    if (slash == std::string::npos)
        return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

} // namespace

std::string read_file(const std::string &path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        fail("%s: cannot open: %s", path.c_str(), errno_text(errno).c_str());
    struct stat st;
    if (::fstat(fd, &st) != 0) {
        int e = errno;
        close_quietly(fd);
        fail("%s: cannot stat: %s", path.c_str(), errno_text(e).c_str());
    }
    if (S_ISDIR(st.st_mode)) {
        close_quietly(fd);
        fail("%s: is a directory", path.c_str());
    }
    std::string out;
    try {
        if (S_ISREG(st.st_mode) && st.st_size > 0)
            out.reserve(static_cast<size_t>(st.st_size));
        char buf[1 << 16];
        for (;;) {
            ssize_t n = ::read(fd, buf, sizeof buf);
            if (n < 0 && errno == EINTR)
                continue;
            if (n < 0) {
                int e = errno;
                close_quietly(fd);
                fail("%s: read error: %s", path.c_str(), errno_text(e).c_str());
            }
            if (n == 0)
                break;
            out.append(buf, static_cast<size_t>(n));
        }
    } catch (...) {
        close_quietly(fd);
        throw;
    }
    close_quietly(fd);
    return out;
}

void write_file_atomic(const std::string &path, const std::string &bytes) {
    static std::atomic<unsigned> counter{0};
    std::string tmp;
    int fd = -1;
    // O_EXCL with a name unique to this process and call; the mode 0666 is
    // filtered by the umask like any new file's.
    for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
        tmp = path + ".tmp." + std::to_string(static_cast<long>(::getpid())) + "." + std::to_string(counter++);
        fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            break;
    }
    if (fd < 0)
        fail("%s: cannot create a temporary file: %s", path.c_str(), errno_text(errno).c_str());
    auto give_up = [&](const char *what) {
        int e = errno;
        close_quietly(fd);
        ::unlink(tmp.c_str());
        fail("%s: %s: %s", path.c_str(), what, errno_text(e).c_str());
    };
    size_t done = 0;
    while (done < bytes.size()) {
        ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0)
            give_up("write error");
        done += static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0)
        give_up("fsync failed");
    if (::close(fd) != 0) {
        fd = -1;
        give_up("close failed");
    }
    fd = -1;
    if (::rename(tmp.c_str(), path.c_str()) != 0)
        give_up("cannot rename the temporary file into place");
    // The rename is durable only once the directory entry is.
    int dfd = ::open(dir_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd); // best effort: some file systems refuse fsync on directories
        ::close(dfd);
    }
}

} // namespace afm_support
