// afm-lcmtypes-samples: writes the encoding of one sample message of every
// afm LCM type (tests/lcm/lcmtypes_samples.h) as DIR/<package.type>.bin,
// or prints every type's fingerprint. For tests/cli/test_lcmtypes.sh, which
// decodes the files with the Python and Java bindings and lcm-spy's type
// database.
#include "lcmtypes_samples.h"

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>

int main(int argc, char **argv) {
    if (argc == 2 && (std::strcmp(argv[1], "-h") == 0 || std::strcmp(argv[1], "--help") == 0)) {
        std::printf("usage: afm-lcmtypes-samples DIR         write DIR/<type>.bin for every afm type\n"
                    "       afm-lcmtypes-samples --fingerprints   print \"<type> 0x<fingerprint>\" lines\n");
        return 0;
    }
    if (argc == 2 && std::strcmp(argv[1], "--fingerprints") == 0) {
        const auto fp = afm_samples::fingerprints();
        for (size_t i = 0; i < fp.size(); ++i)
            std::printf("%s 0x%016" PRIx64 "\n", afm_samples::types()[i].c_str(), uint64_t(fp[i]));
        return 0;
    }
    if (argc != 2) {
        std::fprintf(stderr, "usage: afm-lcmtypes-samples DIR | --fingerprints\n");
        return 2;
    }
    const std::string dir = argv[1];
    bool ok = afm_samples::for_each_encoded([&](const std::string &type, const std::vector<uint8_t> &b) {
        const std::string path = dir + "/" + type + ".bin";
        FILE *f = std::fopen(path.c_str(), "wb");
        if (f == nullptr) {
            std::fprintf(stderr, "afm-lcmtypes-samples: cannot write %s\n", path.c_str());
            return false;
        }
        const bool w = std::fwrite(b.data(), 1, b.size(), f) == b.size();
        return std::fclose(f) == 0 && w;
    });
    return ok ? 0 : 1;
}
