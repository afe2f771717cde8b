// SPDX-License-Identifier: MIT
// Reads one OpenFOAM case the way `polyvol convert` does (points, cells, fields; no faces
// built) and prints what it read: the reader alone, for bench/openfoam_compare.py to time
// under /usr/bin/time beside VTK's vtkOpenFOAMReader (not a Google Benchmark: one process,
// one read, so its peak resident size is the reader's).
//   bench_openfoam_read CASE [TIME]
#include <chrono>
#include <cstdio>
#include <exception>

#include "polyvol/convert/openfoam.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: bench_openfoam_read CASE [TIME]\n");
        return 1;
    }
    try {
        const auto start = std::chrono::steady_clock::now();
        const polyvol::MeshData m = polyvol::read_openfoam_data(argv[1], argc > 2 ? argv[2] : "");
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        double sum = 0;
        if (const auto* p = m.cell_properties.find<double>("p"))
            for (double v : *p) sum += v;
        std::printf("{\"points\": %zu, \"cells\": %zu, \"sum_p\": %.17g, \"read_seconds\": %.3f}\n", m.positions.size(),
                    m.cells.size(), sum, s);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
}
