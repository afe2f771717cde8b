// SPDX-License-Identifier: MIT
#pragma once
/// What rendering a scene at a size will hold, for the memory guard (polyvol/mesh/memory.hpp)
/// to check before the Renderer is built: the view-independent cache per face and vertex, the
/// per-frame projected vertices and triangle set-ups, and per pixel the float RGBA image
/// (or x-ray value), the 8-bit PNG copy and about one fragment (16 bytes) of tile bins;
/// fragment lists themselves are per tile and thread, so they do not grow with the image.
/// Large scenes do not keep triangle set-ups (renderer.hpp, max_stored_setup_bytes).
#include <algorithm>
#include <cstdint>

#include "polyvol/mesh/memory.hpp"
#include "polyvol/mesh/scene.hpp"

namespace polyvol {

/// Bytes for `frames` images of width x height (all kept when x-ray frames share one
/// normalisation; one otherwise) over `scene`'s faces and vertices.
inline std::uint64_t estimate_render_bytes(const Scene& scene, int width, int height, int frames_kept = 1) {
    std::uint64_t faces = 0, vertices = 0;
    for (const Grid& g : scene.grids()) {
        faces = saturating_add(faces, g.topology.n_faces());
        vertices = saturating_add(vertices, g.topology.n_vertices());
    }
    for (const Surface& s : scene.surfaces()) {
        faces = saturating_add(faces, s.triangles.size());
        vertices = saturating_add(vertices, s.positions.size());
    }
    // Per face, up to two triangles (a quad): their vertex indices (12 bytes each), its
    // flags, part, side values and triangle offset (16), its bin item (12) and a tile entry
    // (4). Stored triangle set-ups (about 68 bytes each, twice: per chunk and in one list)
    // only while the scene's fit RenderOptions::max_stored_setup_bytes (default 256 MB):
    // at most 512 MB.
    const std::uint64_t per_face = 2 * 12 + 16 + 12 + 4;
    const std::uint64_t stored_setups = std::min<std::uint64_t>(saturating_mul(faces, 2 * 2 * 68), std::uint64_t{512} << 20);
    const std::uint64_t per_vertex = 4 + 20;
    const std::uint64_t pixels = std::uint64_t(width > 0 ? width : 0) * std::uint64_t(height > 0 ? height : 0);
    const std::uint64_t per_pixel = 4 * sizeof(float) + 4 + 16;
    std::uint64_t bytes = saturating_add(saturating_mul(faces, per_face), saturating_mul(vertices, per_vertex));
    bytes = saturating_add(bytes, stored_setups);
    bytes = saturating_add(bytes, saturating_mul(saturating_mul(pixels, per_pixel), std::uint64_t(frames_kept > 1 ? frames_kept : 1)));
    return bytes;
}

}  // namespace polyvol
