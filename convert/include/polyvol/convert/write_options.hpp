// SPDX-License-Identifier: MIT
#pragma once
/// How a mesh writer encodes its file; one typed struct for every format.
#include <string>
#include <vector>

namespace polyvol {

enum class Encoding {
    ascii,       ///< text (numbers printed so that they read back exactly)
    binary,      ///< the format's binary form (VTK legacy BINARY, Gmsh binary, .meshb, raw XML data)
    compressed,  ///< VTK XML with zlib-compressed data; other formats write binary
};

struct WriteOptions {
    Encoding encoding = Encoding::binary;
    /// Vertex and cell properties to write, by name; every property when empty. A name no
    /// property has is an error.
    std::vector<std::string> fields;
    /// VTK XML: binary data in one appended raw section (true) or inline base64 (false).
    bool vtk_appended = true;
    /// VTK XML: 4 (UInt32) or 8 (UInt64) byte headers before binary data.
    int vtk_header_bytes = 8;
    /// VTK XML compressed: libdeflate's zlib level, 0 (stored) to 12 (smallest, slowest).
    /// 1 by measurement (BENCHMARKS.md): on a 1-million-tetrahedron mesh the fastest, and its
    /// file 2 % larger than the smallest of levels 1-9 (4; 6 and 9 come out larger still).
    int compression_level = 1;
    /// Gmsh: 41 (MSH 4.1) or 22 (MSH 2.2).
    int gmsh_version = 41;
};

}  // namespace polyvol
