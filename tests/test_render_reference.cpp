// SPDX-License-Identifier: MIT
// The fast renderer against the slow reference ray marcher (render_reference.cpp) on small
// tetrahedral and hexahedral scenes: colour and x-ray images agree to RMS < 1e-5 for one grid
// (measured: at most 4.3e-6), 1e-4 with IBLANK holes (1.4e-5) and 5e-4 where grids overlap (6.6e-5).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;
using namespace polyvol::test;

namespace {

TransferFunction test_tf() {
    return TransferFunction("density",
                            {{0.0, {0.1, 0.2, 0.9}}, {0.35, {0.2, 0.9, 0.4}}, {0.6, {1.0, 0.8, 0.1}},
                             {1.0, {0.9, 0.1, 0.1}}},
                            {{0.0, 0.2}, {0.3, 1.5}, {0.5, 0.0}, {0.7, 0.0}, {0.85, 3.0}, {1.0, 1.0}});
}

double wavy(const glm::dvec3& p) {
    return 0.5 + 0.45 * std::sin(2.1 * p.x + 0.3) * std::cos(1.7 * p.y - 0.2) * std::cos(1.3 * p.z);
}
double linear_field(const glm::dvec3& p) { return 0.1 + 0.35 * p.x + 0.25 * p.y + 0.2 * p.z; }

ReferenceGrid ref_of(const Grid& tets, int priority = 0) {
    return {&tets, tets.vertex_properties.get<double>("density"), priority};
}

Camera view(const Scene& s, double az, double el, int n = 48,
            Projection proj = Projection::orthographic) {
    Bounds b = s.grids()[0].bounds();
    for (const Grid& g : s.grids()) {
        b.min = glm::min(b.min, g.bounds().min);
        b.max = glm::max(b.max, g.bounds().max);
    }
    return orbit_camera(b, az, el, 1.1, n, n, proj);
}

/// RMS of two colour images (printed); writes both to /tmp when POLYVOL_RENDER_DUMP is set
/// and they differ too much.
double compare(const Image& fast, const Image& slow, const char* name) {
    const double rms = rms_difference(fast, slow);
    std::printf("[ rms      ] %-28s %.2e\n", name, rms);
    if (rms >= 1e-5 && std::getenv("POLYVOL_RENDER_DUMP")) {
        write_png(std::string("/tmp/") + name + "_fast.png", fast);
        write_png(std::string("/tmp/") + name + "_slow.png", slow);
    }
    return rms;
}

/// RMS of two x-ray images under their common normalisation (printed).
double compare_xray(const XrayImage& fast, const XrayImage& slow, const char* name) {
    const XrayImage both[2] = {fast, slow};
    const double norm = xray_normalisation(both);
    EXPECT_GT(norm, 0.05) << name;
    const double rms = rms_difference(fast, slow, norm);
    std::printf("[ rms      ] %-28s %.2e\n", name, rms);
    return rms;
}

RenderOptions exact_options() {
    RenderOptions o;
    o.termination_opacity = 1.0;  // the reference never stops early
    return o;
}

}  // namespace

TEST(RenderReference, TetrahedralSceneColour) {
    Scene scene;
    scene.add(split_to_tetrahedra(make_block({5, 5, 5}, {0, 0, 0}, {1, 1, 1}, 0.3, wavy)));
    Renderer r(scene, {});
    ReferenceScene ref;
    ref.grids.push_back(ref_of(scene.grids()[0]));
    const auto tf = test_tf();
    for (auto [az, el] : {std::pair{30.0, 20.0}, std::pair{-70.0, 55.0}}) {
        const Camera cam = view(scene, az, el);
        Image fast;
        const FrameStats st = r.render(cam, tf, exact_options(), fast);
        EXPECT_GT(st.fragments, 0u);
        const Image slow = reference_render(ref, cam, tf);
        EXPECT_LT(compare(fast, slow, "tet colour"), 1e-5) << "az " << az << " el " << el;
    }
}

TEST(RenderReference, TetrahedralScenePerspective) {
    Scene scene;
    scene.add(split_to_tetrahedra(make_block({5, 4, 4}, {0, 0, 0}, {1.2, 1, 0.8}, 0.3, wavy)));
    Renderer r(scene, {});
    ReferenceScene ref;
    ref.grids.push_back(ref_of(scene.grids()[0]));
    const auto tf = test_tf();
    const Camera cam = view(scene, 40, 25, 48, Projection::perspective);
    Image fast;
    r.render(cam, tf, exact_options(), fast);
    EXPECT_LT(compare(fast, reference_render(ref, cam, tf), "tet perspective"), 1e-5);
}

TEST(RenderReference, HexahedralSceneColourAndXray) {
    // Hexahedra with a linear field: the renderer's linear-between-faces scalar is then the
    // trilinear field exactly, and the reference marches the same block split into tets.
    Scene scene;
    scene.add(make_block({5, 4, 6}, {0, 0, 0}, {1, 0.8, 1.2}, 0.0, linear_field));
    const Grid tets = split_to_tetrahedra(scene.grids()[0]);
    Renderer r(scene, {});
    ReferenceScene ref;
    ref.grids.push_back(ref_of(tets));
    const auto tf = test_tf();
    const Camera cam = view(scene, 25, 30);
    Image fast;
    r.render(cam, tf, exact_options(), fast);
    EXPECT_LT(compare(fast, reference_render(ref, cam, tf), "hex colour"), 1e-5);

    const XrayRamp ramp{0.2, 0.7};
    XrayImage xf;
    r.render_xray(cam, ramp, exact_options(), xf);
    const XrayImage xs = reference_xray(ref, cam, ramp);
    const XrayImage both[2] = {xf, xs};
    const double norm = xray_normalisation(both);
    EXPECT_GT(norm, 0.1);
    EXPECT_LT(compare_xray(xf, xs, "hex x-ray"), 1e-5);
}

TEST(RenderReference, TetrahedralXray) {
    Scene scene;
    scene.add(split_to_tetrahedra(make_block({5, 5, 5}, {0, 0, 0}, {1, 1, 1}, 0.3, wavy)));
    Renderer r(scene, {});
    ReferenceScene ref;
    ref.grids.push_back(ref_of(scene.grids()[0]));
    const XrayRamp ramp{0.3, 0.8};
    const Camera cam = view(scene, 60, -15);
    XrayImage xf;
    r.render_xray(cam, ramp, {}, xf);
    EXPECT_LT(compare_xray(xf, reference_xray(ref, cam, ramp), "tet x-ray"), 1e-5);
}

TEST(RenderReference, TwoOverlappingGridsEveryRule) {
    Scene scene;
    scene.add(split_to_tetrahedra(make_block({5, 4, 4}, {0, 0, 0}, {1, 1, 1}, 0.25, wavy)));
    scene.add(split_to_tetrahedra(make_block({4, 5, 4}, {0.55, 0.2, 0.1}, {1.5, 1.1, 0.9}, 0.25, linear_field)));
    Renderer r(scene, {});
    ReferenceScene ref;
    ref.grids.push_back(ref_of(scene.grids()[0], 1));
    ref.grids.push_back(ref_of(scene.grids()[1], 2));
    const auto tf = test_tf();
    const Camera cam = view(scene, 35, 25);
    for (OverlapRule rule : {OverlapRule::average, OverlapRule::sum, OverlapRule::priority}) {
        RenderOptions o = exact_options();
        o.overlap = rule;
        o.priority = {1, 2};
        ReferenceOptions ro;
        ro.overlap = rule;
        Image fast;
        r.render(cam, tf, o, fast);
        const char* names[3][2] = {{"overlap average colour", "overlap average x-ray"},
                                   {"overlap sum colour", "overlap sum x-ray"},
                                   {"overlap priority colour", "overlap priority x-ray"}};
        const auto& name = names[static_cast<int>(rule)];
        EXPECT_LT(compare(fast, reference_render(ref, cam, tf, ro), name[0]), 5e-4);
        XrayImage xf;
        r.render_xray(cam, {0.2, 0.9}, o, xf);
        EXPECT_LT(compare_xray(xf, reference_xray(ref, cam, {0.2, 0.9}, ro), name[1]), 5e-4);
    }
}

TEST(RenderReference, OpaqueWallEndsRays) {
    // A hexahedral block whose k = 1 face is an opaque wall, seen through the volume.
    Scene scene;
    scene.add(make_block({4, 4, 5}, {0, 0, 0}, {1, 1, 1}, 0.0, linear_field));
    const Grid tets = split_to_tetrahedra(scene.grids()[0]);
    RenderSetup setup;
    setup.walls.push_back(block_wall_faces(scene.grids()[0], "k=1"));
    Renderer r(scene, setup);
    ReferenceScene ref;
    ref.grids.push_back(ref_of(tets));
    ref.opaque = block_face_triangles(scene.grids()[0], 2, 0);
    ref.opaque_rgb.assign(ref.opaque.size(), RenderOptions{}.wall_rgb);
    const auto tf = test_tf();
    const Camera cam = view(scene, 20, 30);  // looks down -z onto the k = 1 wall at z = 0
    Image fast;
    const FrameStats st = r.render(cam, tf, exact_options(), fast);
    EXPECT_GT(st.rays_terminated, 100u);
    EXPECT_LT(compare(fast, reference_render(ref, cam, tf), "opaque wall"), 1e-5);
}

TEST(RenderReference, IblankHoleInConcaveBlock) {
    // Blank one corner point of a block: the hexahedra around it leave, the block becomes
    // concave and rays enter and leave it twice.
    const std::array<Index, 3> dims{5, 5, 4};
    std::vector<std::int32_t> iblank(5 * 5 * 4, 1);
    iblank[2 + 5 * (2 + 5 * 3)] = 0;  // a point on the top face: a notch
    iblank[2 + 5 * (1 + 5 * 3)] = 0;
    const auto tf = test_tf();
    // Tetrahedra with a wavy field, and hexahedra with a linear one (see above).
    for (bool hexahedra : {false, true}) {
        Scene scene;
        Grid block = make_block(dims, {0, 0, 0}, {1, 1, 0.8}, 0.0, hexahedra ? linear_field : wavy, iblank);
        const Grid tets = split_to_tetrahedra(block);
        scene.add(hexahedra ? std::move(block) : split_to_tetrahedra(block));
        Renderer r(scene, {});
        ReferenceScene ref;
        ref.grids.push_back(ref_of(tets));
        const Camera cam = view(scene, 70, 15);
        Image fast;
        r.render(cam, tf, exact_options(), fast);
        EXPECT_LT(compare(fast, reference_render(ref, cam, tf), hexahedra ? "iblank hex" : "iblank tet"), 1e-4);
    }
}

TEST(RenderReference, CameraInsideTetrahedralBlock) {
    // The eye inside the block: faces crossing the near plane are clipped, and the cells it
    // cuts give caps that start the rays inside the grid with the scalar of the near plane.
    Scene scene;
    scene.add(split_to_tetrahedra(make_block({5, 5, 5}, {0, 0, 0}, {1, 1, 1}, 0.3, wavy)));
    Renderer r(scene, {});
    ReferenceScene ref;
    ref.grids.push_back(ref_of(scene.grids()[0]));
    const auto tf = test_tf();
    Camera cam;
    cam.projection = Projection::perspective;
    cam.eye = {0.46, 0.53, 0.61};
    cam.centre = {0.52, 0.41, 0.0};
    cam.fov_y_degrees = 75.0;
    cam.width = cam.height = 48;
    for (double near : {0.0, 0.15}) {  // automatic (1e-3 of the eye-centre distance), and deep in the block
        cam.near_distance = near;
        Image fast;
        const FrameStats st = r.render(cam, tf, exact_options(), fast);
        EXPECT_GT(st.cap_triangles, 0u);
        EXPECT_GT(st.faces_clipped, 0u);
        EXPECT_GT(st.culled_behind, 0u);
        EXPECT_EQ(st.faces_drawn + st.culled_empty + st.culled_inactive + st.culled_behind + st.culled_outside +
                      st.culled_no_pixel,
                  st.faces);
        EXPECT_LT(compare(fast, reference_render(ref, cam, tf), near == 0.0 ? "inside, perspective" : "inside, near 0.15"),
                  1e-5);
        XrayImage xf;
        r.render_xray(cam, {0.3, 0.8}, exact_options(), xf);
        EXPECT_LT(compare_xray(xf, reference_xray(ref, cam, {0.3, 0.8}), "inside, x-ray"), 1e-5);
    }
    // Orthographic, the eye plane through the middle of the block.
    Camera ortho;
    ortho.eye = {0.5, 0.5, 0.45};
    ortho.centre = {0.55, 0.45, -1.0};
    ortho.ortho_height = 1.3;
    ortho.width = ortho.height = 48;
    Image fast;
    const FrameStats st = r.render(ortho, tf, exact_options(), fast);
    EXPECT_GT(st.cap_triangles, 0u);
    EXPECT_LT(compare(fast, reference_render(ref, ortho, tf), "inside, orthographic"), 1e-5);
}

TEST(RenderReference, CameraInsideHexahedralBlock) {
    // Hexahedra with a linear field (exact against the tetrahedra the reference marches):
    // caps of cut hexahedra, whose cross-sections have up to six corners.
    Scene scene;
    scene.add(make_block({5, 4, 6}, {0, 0, 0}, {1, 0.8, 1.2}, 0.0, linear_field));
    const Grid tets = split_to_tetrahedra(scene.grids()[0]);
    Renderer r(scene, {});
    ReferenceScene ref;
    ref.grids.push_back(ref_of(tets));
    const auto tf = test_tf();
    Camera cam;
    cam.projection = Projection::perspective;
    cam.eye = {0.37, 0.44, 0.71};
    cam.centre = {0.6, 0.3, 0.0};
    cam.fov_y_degrees = 70.0;
    cam.width = cam.height = 48;
    Image fast;
    const FrameStats st = r.render(cam, tf, exact_options(), fast);
    EXPECT_GT(st.cap_triangles, 0u);
    EXPECT_LT(compare(fast, reference_render(ref, cam, tf), "inside hex"), 1e-5);
}

namespace {

/// 0.6 (inside test_tf's zero-extinction interval [0.5, 0.7]) for x <= 0.45, rising beyond.
double clear_then_rising(const glm::dvec3& p) { return p.x <= 0.45 ? 0.6 : 0.6 + 0.8 * (p.x - 0.45); }

/// Interior faces whose two cells have every vertex value in [lo, hi]: counted from the
/// topology directly, not through the renderer.
std::size_t faces_between_clear_cells(const Grid& g, double lo, double hi) {
    const auto& v = g.vertex_properties.get<double>("density");
    const Topology& t = g.topology;
    auto clear = [&](CellHandle c) {
        for (Index i : t.cell_vertices(c))
            if (v[i] < lo || v[i] > hi) return false;
        return true;
    };
    std::size_t n = 0;
    for (Index f = 0; f < t.n_faces(); ++f) {
        const CellHandle a = t.incident_cell(halfface(FaceHandle(f), 0)), b = t.incident_cell(halfface(FaceHandle(f), 1));
        n += a.is_valid() && b.is_valid() && clear(a) && clear(b);
    }
    return n;
}

}  // namespace

TEST(RenderReference, EmptySpaceSkippingChangesNothingButTheWork) {
    // Half the block has a value of zero extinction: the faces between two such cells are
    // not drawn, the spans behind faces into such cells are skipped, and the image is the
    // same bits as drawing everything, and agrees with the reference.
    for (bool tets : {true, false}) {
        Scene scene;
        Grid block = make_block({7, 5, 5}, {0, 0, 0}, {1.2, 1, 1}, tets ? 0.3 : 0.0, clear_then_rising);
        scene.add(tets ? split_to_tetrahedra(block) : std::move(block));
        const Grid& g = scene.grids()[0];
        const std::size_t expected_empty = faces_between_clear_cells(g, 0.5, 0.7);
        ASSERT_GT(expected_empty, 20u);
        const Grid ref_tets = tets ? Grid{} : split_to_tetrahedra(g);
        ReferenceScene ref;
        ref.grids.push_back(ref_of(tets ? g : ref_tets));
        Renderer r(scene, {});
        const auto tf = test_tf();
        Camera inside;  // the eye in the empty half: caps of empty cells start the rays
        inside.projection = Projection::perspective;
        inside.eye = {0.2, 0.47, 0.52};
        inside.centre = {1.1, 0.5, 0.45};
        inside.fov_y_degrees = 70.0;
        inside.width = inside.height = 40;
        for (const Camera& cam : {view(scene, 30, 20, 40), view(scene, -100, 35, 40, Projection::perspective), inside}) {
            RenderOptions on = exact_options(), off = exact_options();
            off.skip_empty = false;
            Image a, b;
            const FrameStats sa = r.render(cam, tf, on, a);
            const FrameStats sb = r.render(cam, tf, off, b);
            EXPECT_EQ(sb.culled_empty, 0u);
            EXPECT_LT(sa.fragments, sb.fragments);
            EXPECT_EQ(sa.faces_drawn + sa.culled_empty + sa.culled_behind + sa.culled_outside + sa.culled_no_pixel, sa.faces);
            if (&cam != &inside) EXPECT_EQ(sa.culled_empty, expected_empty);  // inside: some are behind the eye
            else EXPECT_GT(sa.cap_triangles, 0u);
            EXPECT_EQ(a.rgba, b.rgba) << (tets ? "tets" : "hex");
            EXPECT_LT(compare(a, reference_render(ref, cam, tf), tets ? "empty skip, tets" : "empty skip, hex"), 2e-5);
        }
        // With a decimation mask: emptiness per region of cells the removed faces join.
        // (1) A mask off on every other face between two empty cells: the regions stay
        // empty, and the faces still on between them are culled.
        const Topology& t = g.topology;
        const auto& value = g.vertex_properties.get<double>("density");
        auto cell_empty = [&](CellHandle c) {
            for (Index i : t.cell_vertices(c))
                if (value[i] < 0.5 || value[i] > 0.7) return false;
            return true;
        };
        auto side = [&](Index f, unsigned k) { return t.incident_cell(halfface(FaceHandle(f), k)); };
        auto between_empty = [&](Index f) {
            return side(f, 0).is_valid() && side(f, 1).is_valid() && cell_empty(side(f, 0)) && cell_empty(side(f, 1));
        };
        std::vector<std::uint8_t> mask(t.n_faces(), 1);
        std::size_t off = 0, seen = 0;
        for (Index f = 0; f < t.n_faces(); ++f)
            if (between_empty(f) && seen++ % 2 == 0) mask[f] = 0, ++off;
        r.set_face_active(0, mask);
        Image c;
        FrameStats st = r.render(view(scene, 30, 20, 40), tf, exact_options(), c);
        EXPECT_EQ(st.culled_inactive, off);
        EXPECT_EQ(st.culled_empty, expected_empty - off);
        // (2) Also off: one face between an empty cell and a full one. That cell's region
        // is no longer empty: its faces on towards empty cells are drawn again.
        CellHandle joined;
        for (Index f = 0; f < t.n_faces() && !joined.is_valid(); ++f) {
            if (!side(f, 0).is_valid() || !side(f, 1).is_valid()) continue;
            for (unsigned k : {0u, 1u})
                if (cell_empty(side(f, k)) && !cell_empty(side(f, 1 - k))) {
                    joined = side(f, k);
                    mask[f] = 0;
                    break;
                }
        }
        ASSERT_TRUE(joined.is_valid());
        // The empty cells the joined cell reaches through faces already off (region (1)).
        std::vector<CellHandle> region{joined};
        for (std::size_t i = 0; i < region.size(); ++i)
            for (Index h : t.cell_halffaces(region[i])) {
                const Index f = h >> 1;
                const CellHandle other = side(f, (h & 1) ^ 1u);
                if (!mask[f] && other.is_valid() && cell_empty(other) &&
                    std::find(region.begin(), region.end(), other) == region.end())
                    region.push_back(other);
            }
        std::size_t uncovered = 0;  // faces on between the region and another empty cell
        for (Index f = 0; f < t.n_faces(); ++f) {
            if (!mask[f] || !between_empty(f)) continue;
            const bool in0 = std::find(region.begin(), region.end(), side(f, 0)) != region.end();
            const bool in1 = std::find(region.begin(), region.end(), side(f, 1)) != region.end();
            uncovered += in0 || in1;
        }
        ASSERT_GT(uncovered, 0u);
        r.set_face_active(0, mask);
        st = r.render(view(scene, 30, 20, 40), tf, exact_options(), c);
        EXPECT_EQ(st.culled_inactive, off + 1);
        EXPECT_EQ(st.culled_empty, expected_empty - off - uncovered);
        // (3) The paper's decimation, boundaries at the clear interval: the decimated image
        // is the same bits with or without skipping, outside and inside the volume.
        if (tets) scene.grids()[0].topology.build_vertex_neighbours();
        const double boundaries[2] = {0.5, 0.7};
        const Mask dec = decimate(scene.grids()[0], "density", boundaries);
        ASSERT_GT(dec.decimation(), 0.2);
        r.set_face_active(0, dec.face_active);
        for (const Camera& cam : {view(scene, 30, 20, 40), inside}) {
            RenderOptions on = exact_options(), no_skip = exact_options();
            no_skip.skip_empty = false;
            Image a, b;
            const FrameStats sa = r.render(cam, tf, on, a);
            const FrameStats sb = r.render(cam, tf, no_skip, b);
            EXPECT_EQ(sa.culled_inactive, sb.culled_inactive);
            EXPECT_LE(sa.fragments, sb.fragments);
            EXPECT_EQ(a.rgba, b.rgba) << (tets ? "decimated tets" : "decimated hex");
        }
        r.set_face_active(0, {});
        EXPECT_EQ(r.render(view(scene, 30, 20, 40), tf, exact_options(), c).culled_empty, expected_empty);
        // X-ray skips where every ramp is 0: not with a ramp over the clear values, but with
        // ramps that start above them (and a falling one that ends below them), the same
        // faces as in colour, and the same bits as drawing everything.
        XrayImage x;
        EXPECT_EQ(r.render_xray(view(scene, 30, 20, 40), {0.3, 0.9}, exact_options(), x).culled_empty, 0u);
        const XrayRamp zero_on_clear[3] = {{0.7, 1.5}, {0.75, 1.2}, {0.5, 0.1}};
        for (bool decimated : {false, true}) {
            r.set_face_active(0, decimated ? dec.face_active : std::vector<std::uint8_t>{});
            for (const Camera& cam : {view(scene, 30, 20, 40), inside}) {
                RenderOptions no_skip = exact_options();
                no_skip.skip_empty = false;
                XrayImage skipped[3], drawn[3];
                const FrameStats sa = r.render_xray(cam, zero_on_clear, exact_options(), skipped);
                const FrameStats sb = r.render_xray(cam, zero_on_clear, no_skip, drawn);
                if (!decimated && &cam != &inside) {
                    EXPECT_EQ(sa.culled_empty, expected_empty);
                } else if (!decimated) {
                    EXPECT_GT(sa.culled_empty, 0u);
                }
                EXPECT_EQ(sb.culled_empty, 0u);
                EXPECT_LE(sa.fragments, sb.fragments);
                for (int k = 0; k < 3; ++k)
                    EXPECT_EQ(skipped[k].value, drawn[k].value) << k << (decimated ? " decimated" : "");
                EXPECT_GT(*std::max_element(skipped[0].value.begin(), skipped[0].value.end()), 0.01f);
            }
        }
        r.set_face_active(0, {});
    }
}

TEST(RenderReference, EmptySpaceSkippingWithSurfacesAndOverlappingGrids) {
    // Sum and priority: an empty grid's span adds nothing, so its empty faces are culled;
    // average mixes values, so nothing is culled. A surface in the scene changes nothing.
    Scene scene;
    scene.add(make_block({6, 5, 5}, {0, 0, 0}, {1.2, 1, 1}, 0.2, clear_then_rising));
    scene.add(split_to_tetrahedra(make_block({5, 5, 5}, {0.3, 0.2, 0.1}, {1.3, 1.2, 1.1}, 0.25, clear_then_rising)));
    Surface plate;  // behind part of the volume
    plate.positions = {{-1, -1, 0.45}, {0.6, -1, 0.45}, {0.6, 2, 0.45}, {-1, 2, 0.45}};
    plate.triangles = {{0, 1, 2}, {0, 2, 3}};
    Scene with_surface;
    with_surface.add(make_block({6, 5, 5}, {0, 0, 0}, {1.2, 1, 1}, 0.2, clear_then_rising));
    with_surface.add_surface(plate);
    const auto tf = test_tf();
    struct Case {
        Scene* scene;
        OverlapRule rule;
        bool culls;
    };
    for (const Case& c : {Case{&scene, OverlapRule::sum, true}, Case{&scene, OverlapRule::priority, true},
                          Case{&scene, OverlapRule::average, false}, Case{&with_surface, OverlapRule::average, true}}) {
        Renderer r(*c.scene, {});
        for (const Camera& cam : {view(*c.scene, 30, 20, 40), view(*c.scene, -120, 40, 40, Projection::perspective)}) {
            RenderOptions on = exact_options(), off = exact_options();
            on.overlap = off.overlap = c.rule;
            if (c.scene == &scene) on.priority = off.priority = {1, 2};
            off.skip_empty = false;
            Image a, b;
            const FrameStats sa = r.render(cam, tf, on, a);
            const FrameStats sb = r.render(cam, tf, off, b);
            EXPECT_EQ(sa.culled_empty > 0, c.culls) << static_cast<int>(c.rule);
            EXPECT_EQ(sb.culled_empty, 0u);
            EXPECT_EQ(a.rgba, b.rgba) << static_cast<int>(c.rule) << (c.scene == &with_surface ? " surface" : "");
        }
    }
}
