// SPDX-License-Identifier: MIT
// polyvol-tetgen [REQUEST|-] [RESPONSE|-]: runs TetGen's tetrahedralize() on one request
// in polyvol's wire format (polyvol/convert/tetgen_wire.hpp) and writes the mesh back in the
// same format. '-' or a missing argument means stdin / stdout. Exit codes and their meaning:
// tetgen_wire::exit_code; a message on stderr says what went wrong.
//
// This program is linked with TetGen (AGPL-3.0); see the README's licence section.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include <tetgen.h>

#include "polyvol/convert/tetgen_wire.hpp"

namespace wire = polyvol::tetgen_wire;

namespace {

bool read_all(const std::string& path, std::vector<std::uint8_t>& out) {
    std::FILE* f = path == "-" ? stdin : std::fopen(path.c_str(), "rb");
    if (!f) return false;
    std::uint8_t buf[1 << 16];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.insert(out.end(), buf, buf + n);
    const bool ok = !std::ferror(f);
    if (f != stdin) std::fclose(f);
    return ok;
}

bool write_all(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::FILE* f = path == "-" ? stdout : std::fopen(path.c_str(), "wb");
    if (!f) return false;
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    ok = (f == stdout ? std::fflush(f) == 0 : std::fclose(f) == 0) && ok;
    return ok;
}

// ours -> tetgenio. tetgenio frees its arrays with delete[], so they are allocated with new[].
void fill_input(const wire::Message& m, tetgenio& in) {
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(m.n_points());
    in.pointlist = new REAL[m.points.size()];
    std::copy(m.points.begin(), m.points.end(), in.pointlist);
    in.numberofpointattributes = static_cast<int>(m.n_attributes);
    if (m.n_attributes > 0) {
        in.pointattributelist = new REAL[m.attributes.size()];
        std::copy(m.attributes.begin(), m.attributes.end(), in.pointattributelist);
    }
    if (m.corners == 3) {
        const int n = static_cast<int>(m.n_cells());
        in.numberoffacets = n;
        in.facetlist = new tetgenio::facet[static_cast<std::size_t>(n)];
        in.facetmarkerlist = nullptr;
        for (int t = 0; t < n; ++t) {
            tetgenio::facet& f = in.facetlist[t];
            f.numberofpolygons = 1;
            f.polygonlist = new tetgenio::polygon[1];
            f.numberofholes = 0;
            f.holelist = nullptr;
            f.polygonlist[0].numberofvertices = 3;
            f.polygonlist[0].vertexlist = new int[3];
            for (int c = 0; c < 3; ++c) f.polygonlist[0].vertexlist[c] = m.cells[std::size_t(3 * t + c)];
        }
    }
}

// tetgenio -> ours.
wire::Message take_output(const tetgenio& out) {
    wire::Message r;
    r.kind = wire::Kind::response;
    const auto n = static_cast<std::size_t>(out.numberofpoints);
    r.points.assign(out.pointlist, out.pointlist + 3 * n);
    r.n_attributes = static_cast<std::uint32_t>(out.numberofpointattributes);
    if (r.n_attributes > 0 && out.pointattributelist)
        r.attributes.assign(out.pointattributelist, out.pointattributelist + n * r.n_attributes);
    r.corners = 4;
    const auto corners = static_cast<std::size_t>(out.numberofcorners);
    const auto n_tets = static_cast<std::size_t>(out.numberoftetrahedra);
    r.cells.reserve(4 * n_tets);
    for (std::size_t t = 0; t < n_tets; ++t)  // corners only (second-order nodes follow them)
        for (std::size_t c = 0; c < 4; ++c) r.cells.push_back(out.tetrahedronlist[t * corners + c] - out.firstnumber);
    return r;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc > 3 || (argc > 1 && std::string(argv[1]) == "--help")) {
        std::fprintf(stderr, "usage: polyvol-tetgen [REQUEST|-] [RESPONSE|-]\n");
        return wire::exit_code::usage;
    }
    const std::string in_path = argc > 1 ? argv[1] : "-";
    const std::string out_path = argc > 2 ? argv[2] : "-";
    std::vector<std::uint8_t> bytes;
    if (!read_all(in_path, bytes)) {
        std::fprintf(stderr, "polyvol-tetgen: cannot read the request %s\n", in_path.c_str());
        return wire::exit_code::io;
    }
    wire::Message request;
    try {
        request = wire::decode(bytes);
        if (request.kind != wire::Kind::request) throw wire::FormatError("not a request", 8);
        if (request.corners == 4) throw wire::FormatError("a request carries triangles or no cells", 0);
    } catch (const wire::FormatError& e) {
        std::fprintf(stderr, "polyvol-tetgen: malformed request: %s\n", e.what());
        return wire::exit_code::bad_request;
    }
    bytes.clear();
    bytes.shrink_to_fit();

    // TetGen prints to stdout; keep it off a response written there.
    const int saved_stdout = out_path == "-" ? dup(STDOUT_FILENO) : -1;
    if (saved_stdout >= 0) dup2(STDERR_FILENO, STDOUT_FILENO);
    std::vector<std::uint8_t> response;
    int code = wire::exit_code::ok;
    try {
        tetgenio in, out;
        fill_input(request, in);
        std::vector<char> switches(request.switches.begin(), request.switches.end());
        switches.push_back('\0');
        request = {};
        tetrahedralize(switches.data(), &in, &out);
        response = wire::encode(take_output(out));
    } catch (int x) {
        std::fprintf(stderr, "polyvol-tetgen: TetGen error %d: %s\n", x, wire::tetgen_code_meaning(x));
        code = wire::exit_code::tetgen_base + (x > 0 && x < 30 ? x : 29);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "polyvol-tetgen: out of memory\n");
        code = wire::exit_code::tetgen_base + 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "polyvol-tetgen: %s\n", e.what());
        code = wire::exit_code::internal;
    }
    std::fflush(stdout);
    if (saved_stdout >= 0) {
        dup2(saved_stdout, STDOUT_FILENO);
        close(saved_stdout);
    }
    if (code != wire::exit_code::ok) return code;
    if (!write_all(out_path, response)) {
        std::fprintf(stderr, "polyvol-tetgen: cannot write the response %s\n", out_path.c_str());
        return wire::exit_code::io;
    }
    return wire::exit_code::ok;
}
