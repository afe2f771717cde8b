// SPDX-License-Identifier: MIT
#include "polyvol/render/walls.hpp"

#include <cctype>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

std::vector<std::uint8_t> block_wall_faces(const Grid& grid, const std::string& spec) {
    if (grid.kind != GridKind::curvilinear)
        throw Error("wall '" + spec + "': grid '" + grid.name + "' is not a curvilinear block");
    std::string s;
    for (char c : spec)
        if (!std::isspace(static_cast<unsigned char>(c))) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (s.empty() || (s[0] != 'i' && s[0] != 'j' && s[0] != 'k'))
        throw Error("wall '" + spec + "' must name i, j or k, e.g. k=1 or kmax");
    const int axis = s[0] - 'i';
    const Index n = grid.dims[static_cast<std::size_t>(axis)];
    std::string rest = s.substr(1);
    if (!rest.empty() && rest[0] == '=') rest = rest.substr(1);
    Index index = 0;
    if (rest == "min" || rest == "1") index = 0;
    else if (rest == "max") index = n - 1;
    else {
        try {
            std::size_t used = 0;
            const long v = std::stol(rest, &used);
            if (used != rest.size() || v < 1 || v > static_cast<long>(n)) throw Error("");
            index = static_cast<Index>(v - 1);
        } catch (...) {
            throw Error("wall '" + spec + "': index must be 1.." + std::to_string(n) + ", min or max");
        }
    }
    const Topology& t = grid.topology;
    std::vector<std::uint8_t> flags(t.n_faces(), 0);
    const Index ni = grid.dims[0], nj = grid.dims[1];
    auto coord = [&](Index v) {
        const Index c[3] = {v % ni, (v / ni) % nj, v / (ni * nj)};
        return c[axis];
    };
    for (Index f = 0; f < t.n_faces(); ++f) {
        if (!t.is_boundary(FaceHandle(f))) continue;
        bool on = true;
        for (Index v : t.face_vertices(FaceHandle(f)))
            if (coord(v) != index) { on = false; break; }
        flags[f] = on ? 1 : 0;
    }
    return flags;
}

}  // namespace polyvol
