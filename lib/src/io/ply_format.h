// The PLY header model shared by the reader and its tests.
// Format: Greg Turk, "The PLY Polygon File Format" (1994), and the later
// sized type names (int8 ... float64) that VTK and others write.
#ifndef AFM_SRC_IO_PLY_FORMAT_H
#define AFM_SRC_IO_PLY_FORMAT_H

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace afm {
namespace io {

enum class PlyType : uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

inline size_t ply_type_size(PlyType t) {
    switch (t) {
    case PlyType::i8:
    case PlyType::u8: return 1;
    case PlyType::i16:
    case PlyType::u16: return 2;
    case PlyType::i32:
    case PlyType::u32:
    case PlyType::f32: return 4;
    case PlyType::f64: return 8;
    }
    return 0;
}

inline bool ply_type_is_float(PlyType t) { return t == PlyType::f32 || t == PlyType::f64; }

struct PlyProperty {
    std::string name;
    bool is_list = false;
    PlyType type = PlyType::f32;       // the scalar's type, or the list items'
    PlyType count_type = PlyType::u8;  // lists only
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> props;
    size_t line = 0; // header line that declared it, for messages
};

enum class PlyEncoding { ascii, binary_le, binary_be };

struct PlyHeader {
    PlyEncoding encoding = PlyEncoding::ascii;
    std::vector<PlyElement> elements;
    size_t body_offset = 0; // first byte after "end_header\n"
    size_t lines = 0;       // header lines, so ASCII body line numbers continue
};

} // namespace io
} // namespace afm

#endif
