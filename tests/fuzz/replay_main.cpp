// main() for a libFuzzer harness without libFuzzer: runs the harness once on
// each file named, or on every file of each directory named (in name
// order), without mutation, and exits 0 if none crashed or aborted. `make
// test` links every tests/fuzz/fuzz_NAME.cpp with this (the normal compiler,
// the build's sanitizers under SAN=1) and replays tests/fuzz/seeds/NAME/, so
// every input a fuzzer ever found is tried on every run, not by chance
// (tests/cli/test_fuzz_seeds.sh). libFuzzer's own main is not used here
// because it needs clang's runtime, which `make test` does not.
//
//   build/tests/fuzz/replay_cloud tests/fuzz/seeds/cloud
#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <dirent.h>
#include <sys/stat.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
extern "C" __attribute__((weak)) int LLVMFuzzerInitialize(int *argc, char ***argv);

namespace {

bool is_dir(const std::string &path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// The regular files of a directory, by name.
bool list(const std::string &dir, std::vector<std::string> &out) {
    DIR *d = opendir(dir.c_str());
    if (!d)
        return false;
    std::vector<std::string> names;
    while (const dirent *e = readdir(d))
        if (e->d_name[0] != '.')
            names.push_back(e->d_name);
    closedir(d);
    std::sort(names.begin(), names.end());
    for (const std::string &n : names)
        if (!is_dir(dir + "/" + n))
            out.push_back(dir + "/" + n);
    return true;
}

bool read_file(const std::string &path, std::vector<uint8_t> &bytes) {
    FILE *f = std::fopen(path.c_str(), "rb");
    if (!f)
        return false;
    uint8_t buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0)
        bytes.insert(bytes.end(), buf, buf + n);
    const bool ok = !std::ferror(f);
    std::fclose(f);
    return ok;
}

} // namespace

int main(int argc, char **argv) {
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
        std::fprintf(argc < 2 ? stderr : stdout,
                     "usage: %s FILE_OR_DIR...\n"
                     "Runs this fuzz harness once on each file (every file of a directory), without\n"
                     "mutation; exits non-zero on the first input it cannot read. A crash aborts.\n",
                     argv[0]);
        return argc < 2 ? 2 : 0;
    }
    std::vector<std::string> inputs;
    for (int i = 1; i < argc; ++i) {
        if (is_dir(argv[i])) {
            if (!list(argv[i], inputs)) {
                std::fprintf(stderr, "%s: cannot list %s: %s\n", argv[0], argv[i], std::strerror(errno));
                return 1;
            }
        } else {
            inputs.push_back(argv[i]);
        }
    }
    if (LLVMFuzzerInitialize)
        LLVMFuzzerInitialize(&argc, &argv);
    for (const std::string &path : inputs) {
        std::vector<uint8_t> bytes;
        if (!read_file(path, bytes)) {
            std::fprintf(stderr, "%s: cannot read %s: %s\n", argv[0], path.c_str(), std::strerror(errno));
            return 1;
        }
        std::fprintf(stderr, "replay: %s (%zu bytes)\n", path.c_str(), bytes.size());
        // A heap copy of exactly its size (never NULL), as libFuzzer gives,
        // so that ASan sees a harness that reads past the end.
        std::unique_ptr<uint8_t[]> exact(new uint8_t[bytes.empty() ? 1 : bytes.size()]);
        std::copy(bytes.begin(), bytes.end(), exact.get());
        LLVMFuzzerTestOneInput(exact.get(), bytes.size());
    }
    std::printf("replay: %zu inputs, no crash\n", inputs.size());
    return 0;
}
