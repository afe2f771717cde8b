// SPDX-License-Identifier: MIT
#pragma once
/// The polygon-based volume renderer (Gibbs et al. 1997, section 3; Wilhelms et al. 1996).
///
/// Each face of each grid is split into triangles once (a fan from its smallest vertex
/// index, so a quad is cut by the diagonal through that vertex, the same from both of its
/// cells); this and the field's per-vertex values are cached at construction. Per frame:
/// project the vertices, cull faces (inactive in the mask, behind the eye, outside the
/// image, or whose bounding box holds no pixel centre / zero area), bin triangles to
/// 16 x 16 pixel tiles, and per tile (in parallel) rasterise fragments, sort them per pixel
/// by depth and walk them front to back.
///
/// Rules.
/// - Coverage: pixel centres only; vertices snap to 1/16384 pixel and edge functions are
///   exact integers; a centre on an edge belongs to the triangle for which the edge, in the
///   triangle's counter-clockwise screen order, points down or exactly left (an equivalent of
///   the top-left rule). A centre on an edge shared by two triangles of one surface, or on a
///   shared vertex, is covered exactly once; faces seen edge-on have zero area and are culled.
/// - Inside tracking: a boundary face's orientation on screen says whether the ray enters
///   its grid there (it sees the outside of the face) or leaves. Each grid counts entries
///   minus exits (never below 0) along the ray; the grid holds the ray while the count is
///   positive. Concave grids (the blunt fin around its fin) and IBLANK holes simply enter
///   and leave several times. Decimation never removes boundary faces, so this count does
///   not depend on the mask.
/// - Between two consecutive fragments of one grid the scalar varies linearly from the
///   value behind the first to the value in front of the second (with vertex data both are
///   the interpolated vertex values; with cell-constant data they are the values of the
///   cells on each side of the face). With decimated faces the span between consecutive
///   remaining fragments is one such segment.
/// - Overlapping grids: all fragments of all grids are sorted together; on each span between
///   consecutive fragments of any grid, the grids holding the ray combine by
///   OverlapRule: `average` (default) averages their scalars and applies the transfer
///   function once; `sum` adds their media (extinctions add, each emits its own colour);
///   `priority` uses the grid with the highest priority alone.
/// - Opaque fragments (walls marked per face, Surface meshes) are shaded with a headlight,
///   0.25 + 0.75 |cos(normal, view)|, and end the ray. So does opacity reaching
///   `termination_opacity`.
/// - Segment integration: see segment_integration.hpp (exact, split at control points).
///
/// The image does not depend on the thread count: tiles are independent and each does its
/// work in a fixed order.
///
/// Near plane: rays start on it (CameraFrame::near). Faces crossing it, or with a vertex more
/// than 65,536 pixels off the image (the guard band that keeps edge functions exact), are
/// clipped in camera space (to the near plane and to 32,768 pixels around the image), values
/// interpolated along the cut edges; faces entirely behind it are culled. A grid the near plane
/// cuts gets caps: the cross-section of each cut cell, bounded by where the cell's triangulated
/// faces cross the plane and fanned from its centroid, as fragments that enter the grid, so an
/// eye inside a grid sees the grid from the near plane on, with the scalar interpolated there
/// (exact for tetrahedra).  One Renderer renders one
/// frame at a time (its buffers are pooled across frames); use one Renderer per thread that
/// renders.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/scene.hpp"
#include "polyvol/render/camera.hpp"
#include "polyvol/render/image.hpp"
#include "polyvol/render/segment_integration.hpp"
#include "polyvol/render/transfer_function.hpp"
#include "polyvol/render/walls.hpp"

namespace polyvol {

/// How a field stored per cell is rendered.
enum class CellData {
    average_to_vertices,  ///< each vertex takes the mean of the cells around it (default)
    constant_per_cell,    ///< each cell's value, constant inside it
};

enum class OverlapRule { average, sum, priority };
/// "average", "sum" or "priority"; throws polyvol::Error naming the three otherwise.
OverlapRule parse_overlap_rule(std::string_view name);

/// What the renderer caches: does not depend on the view or the transfer function.
struct RenderSetup {
    /// The field to render, a vertex or cell property (double) of every grid.
    std::string field = "density";
    CellData cell_data = CellData::average_to_vertices;
    /// Per grid (scene order): one flag per face, 1 = opaque wall. Missing or empty: none.
    std::vector<std::vector<std::uint8_t>> walls;
    // Opaque surface meshes come from Scene::surfaces().
};

struct RenderOptions {
    OverlapRule overlap = OverlapRule::average;
    /// Per grid (scene order); the highest wins under OverlapRule::priority. Empty: the
    /// earlier grid wins.
    std::vector<int> priority;
    /// Stop a ray once its opacity (1 - transmittance) reaches this; >= 1 never stops early.
    double termination_opacity = 0.998;
    glm::dvec3 background{0.0};
    glm::dvec3 wall_rgb{0.75, 0.75, 0.75};
    /// Empty-space skipping (colour, one grid, no decimation mask): faces between two cells
    /// whose whole value range has zero extinction are not drawn, and the span behind a face
    /// into such a cell costs nothing. The image is the same either way.
    bool skip_empty = true;
    /// A frame keeps every drawn triangle's set-up for its tiles while the scene's triangles'
    /// set-ups fit this many bytes (about 68 a triangle); beyond, each face is set up again
    /// in each tile it covers, a little slower and a few bytes a face. The image is the same
    /// either way.
    std::size_t max_stored_setup_bytes = std::size_t{256} << 20;
    /// Colour, one grid: how many pixels the compositor walks at once, in SIMD lanes: 4
    /// (where the processor has AVX2, chosen at run time; one at a time elsewhere) or 1. The
    /// image is the same to the bit either way.
    int pixel_lanes = 4;
};

/// What one frame did. Face counts add up: drawn + all culled = faces of the scene.
struct FrameStats {
    std::size_t faces = 0;
    std::size_t faces_drawn = 0;
    std::size_t culled_empty = 0;      ///< between two cells of zero extinction (RenderOptions::skip_empty)
    std::size_t culled_inactive = 0;   ///< off in the decimation mask
    std::size_t culled_behind = 0;     ///< entirely behind the near plane
    std::size_t faces_clipped = 0;     ///< of faces_drawn: clipped at the near plane or the guard band
    std::size_t culled_outside = 0;    ///< bounding box off the image
    std::size_t culled_no_pixel = 0;   ///< zero area, or its bounding box holds no pixel centre
    std::size_t triangles_drawn = 0;
    std::size_t cap_triangles = 0;     ///< near-plane caps: cross-sections of the cells it cuts
    std::size_t fragments = 0;
    std::size_t max_pixel_fragments = 0;  ///< the most fragments one pixel received
    /// Whether the frame kept every drawn triangle's set-up or set faces up again in each
    /// tile they cover (RenderOptions::max_stored_setup_bytes).
    bool setups_stored = true;
    std::size_t tiles = 0;
    std::size_t tiles_empty = 0;
    std::size_t rays_terminated = 0;   ///< by opacity or an opaque surface
    std::size_t segments = 0;          ///< spans integrated with a grid holding the ray
    std::size_t segments_transparent = 0;  ///< of which had zero extinction (cost nothing)
    /// Rebuilding the empty-space regions (RenderOptions::skip_empty) for a new transfer
    /// function or mask; 0 when they were kept from the last frame. Part of total_seconds.
    double empty_space_seconds = 0.0;
    double project_seconds = 0.0;      ///< projection, culling and triangle setup
    double bin_seconds = 0.0;
    double tile_seconds = 0.0;         ///< rasterise, sort, integrate
    double total_seconds = 0.0;
};

/// What a frame at one camera draws of each face, every face active and no empty space
/// culled (Renderer::face_footprint): what any masks and transfer function would draw there
/// follows without rendering (Renderer::count_frame), since a face's fragments do not depend
/// on the others.
struct FaceFootprint {
    Camera camera;
    std::vector<std::uint32_t> fragments;  ///< per face: the pixel centres its triangles cover
    std::vector<std::uint8_t> drawn;       ///< per face: 1 when the cull pass draws it (FrameStats::faces_drawn)
};

/// A frame's counts predicted from a footprint.
struct FrameCounts {
    std::size_t faces_drawn = 0;
    std::size_t fragments = 0;
};

class Renderer {
public:
    /// Caches triangles and scalars of `scene`, which must outlive the renderer. Throws
    /// polyvol::Error when a grid lacks the field, a finite value of it is beyond the float
    /// range the renderer keeps scalars in (|v| > 3.4e38), or a wall array has the wrong size.
    Renderer(const Scene& scene, RenderSetup setup);
    ~Renderer();
    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;

    std::size_t n_grids() const;
    std::size_t n_faces() const;
    /// How the field is taken from grid g: "vertex", "cell, averaged to vertices" or
    /// "cell, constant per cell".
    const std::string& field_association(std::size_t grid) const;
    /// Seconds spent building the cache.
    double setup_seconds() const;
    /// Values of grid g's field that are NaN or infinite (per vertex; per cell with cell
    /// data kept constant per cell). They mark missing data: the spans of a ray that begin
    /// or end on a face with such a value are transparent (see render/README.md).
    std::size_t nonfinite_values(std::size_t grid) const;

    /// The decimation mask of grid g: one flag per face (1 = draw); empty draws all faces.
    void set_face_active(std::size_t grid, std::span<const std::uint8_t> face_active);

    /// Renders a colour image. The transfer function's field, when named, must be the
    /// setup's field.
    FrameStats render(const Camera& camera, const TransferFunction& tf,
                      const RenderOptions& options, Image& out);
    /// Renders the x-ray integral of the ramp (no absorption; opaque surfaces still stop rays).
    FrameStats render_xray(const Camera& camera, const XrayRamp& ramp,
                           const RenderOptions& options, XrayImage& out);
    /// Several ramps in one pass (one sort and walk per pixel): out[r] is the x-ray of
    /// ramps[r]. At most max_xray_ramps; out.size() must equal ramps.size().
    FrameStats render_xray(const Camera& camera, std::span<const XrayRamp> ramps,
                           const RenderOptions& options, std::span<XrayImage> out);
    static constexpr std::size_t max_xray_ramps = 4;

    /// Keeps these views for rendering under many masks (an error metric judging candidate
    /// levels): each camera's frame is projected, culled, binned and rasterised once with
    /// every face drawn, and its fragments kept (16 bytes a fragment, 8 for each face whose
    /// fragments fall in a tile, and 2 bytes a triangle of the scene for all the views),
    /// while the views kept so far fit `max_bytes`. render_kept_xray(v, ...) then walks only
    /// the fragments of the faces the current masks draw. A view whose frame the near plane
    /// or the guard band cuts, that culls a face as behind the eye or off the image, past
    /// the budget or past the 16th, is not kept: render_kept_xray renders it afresh.
    /// Replaces the views kept before (none: keep_views({}, 0)); returns how many were kept.
    std::size_t keep_views(std::span<const Camera> cameras, std::size_t max_bytes);
    /// The cameras keep_views was last given (kept or not), and the bytes the kept hold.
    std::size_t kept_view_count() const;
    std::size_t kept_view_bytes() const;
    /// Counts keep_views calls: tells a caller whether the views it kept are still those.
    std::uint64_t kept_views_id() const;
    /// render_xray(cameras[view], ramps, options, out) for keep_views' cameras: the same
    /// images to the bit, and the same stats but for the times, setups_stored (false) and
    /// tiles_empty (the tiles no fragment of a drawn face reaches; a frame counts those no
    /// drawn face's bounding box reaches).
    FrameStats render_kept_xray(std::size_t view, std::span<const XrayRamp> ramps, const RenderOptions& options,
                                std::span<XrayImage> out);

    /// The footprint of every face at `camera` (one frame's projection, culling and
    /// rasterisation, nothing composited; 5 bytes a face). Throws polyvol::Error for a view in
    /// which a face crosses the near plane or the guard band (it would be clipped).
    FaceFootprint face_footprint(const Camera& camera);
    /// What render(footprint.camera, tf, options, ...) under the current masks would report as
    /// faces_drawn and fragments, counted from the footprint (the empty cells of `tf` under
    /// the masks decided as the frame decides them).
    FrameCounts count_frame(const FaceFootprint& footprint, const TransferFunction& tf, const RenderOptions& options);

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace polyvol
