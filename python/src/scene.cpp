// SPDX-License-Identifier: MIT
// polyvol.Scene and polyvol.Level: scenes from specs or grids, decimation levels, rendering
// and the paper's error metric, over pipeline::Session (one per field, built on first use).
#include <chrono>
#include <cstring>

#include "bindings.hpp"
#include "polyvol/pipeline/report.hpp"

namespace polyvol::python {

// ------------------------------------------------------------------------------ sessions

std::uint64_t PyScene::fingerprint(const std::string& field) const {
    // FNV-1a over the 64-bit words of the field's arrays: what the session copied.
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](const void* data, std::size_t bytes) {
        const auto* p = static_cast<const unsigned char*>(data);
        std::size_t i = 0;
        for (; i + 8 <= bytes; i += 8) {
            std::uint64_t w;
            std::memcpy(&w, p + i, 8);
            h = (h ^ w) * 1099511628211ull;
        }
        for (; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
    };
    for (const Grid& g : scene->grids())
        for (const PropertySet* set : {&g.vertex_properties, &g.cell_properties})
            if (auto it = set->all().find(field); it != set->all().end())
                std::visit(
                    [&]<class A>(const A& v) {
                        if constexpr (std::is_same_v<A, TupleArray>) mix(v.values.data(), v.values.size() * sizeof(double));
                        else mix(v.data(), v.size() * sizeof(v[0]));
                    },
                    it->second);
    return h;
}

pipeline::Session& PyScene::session(const pipeline::SessionSetup& setup) {
    std::string key = setup.field + "|" + (setup.cell_data == CellData::constant_per_cell ? "c" : "a");
    for (const auto& w : setup.walls) key += "|" + w;
    for (auto it = sessions_.begin(); it != sessions_.end(); ++it) {
        if (it->key != key) continue;
        if (!writable_views || fingerprint(setup.field) == it->fingerprint) return *it->session;
        sessions_.erase(it);  // the field changed under its cached copies
        break;
    }
    if (sessions_.size() >= 4) sessions_.erase(sessions_.begin());
    Cached c{key, std::make_unique<pipeline::Session>(scene, setup), fingerprint(setup.field)};
    ++sessions_built;
    sessions_.push_back(std::move(c));
    return *sessions_.back().session;
}

namespace {
std::mutex pool_mutex;
std::vector<std::vector<float>> pool;  // at most pool_size vectors, the largest kept
constexpr std::size_t pool_size = 4;
}  // namespace

std::vector<float> take_pixels() {
    std::lock_guard lock(pool_mutex);
    if (pool.empty()) return {};
    std::vector<float> v = std::move(pool.back());
    pool.pop_back();
    return v;
}

void give_back_pixels(std::vector<float> pixels) {
    if (pixels.capacity() == 0) return;
    std::lock_guard lock(pool_mutex);
    if (pool.size() < pool_size) pool.push_back(std::move(pixels));
}

namespace {

using Clock = std::chrono::steady_clock;

std::shared_ptr<PyScene> load(py::args specs, py::kwargs kwargs) {
    pipeline::SceneRequest r;
    for (auto s : specs) r.specs.push_back(str_of(s));
    if (r.specs.empty()) throw Error("load: give at least one spec (a mesh file, '+' before its data files)");
    py::dict opts(kwargs);
    if (opts.contains("tetrahedra")) {
        r.tetrahedra = opts["tetrahedra"].cast<bool>();
        opts.attr("pop")("tetrahedra");
    }
    r.load = load_options_from(opts);
    Scene scene;
    {
        py::gil_scoped_release nogil;
        scene = r.tetrahedra ? pipeline::load_grids(r) : pipeline::load(r);
    }
    return std::make_shared<PyScene>(std::move(scene));
}

std::shared_ptr<PyScene> scene_of(const std::vector<PyGrid>& grids) {
    Scene s;
    for (const PyGrid& g : grids) s.add(g.grid());  // a copy: the grid stays in its own scene too
    return std::make_shared<PyScene>(std::move(s));
}

std::optional<int> opt_int(py::handle h) { return h.is_none() ? std::nullopt : std::optional<int>(h.cast<int>()); }
std::optional<double> opt_double(py::handle h) {
    return h.is_none() ? std::nullopt : std::optional<double>(h.cast<double>());
}

std::optional<glm::dvec3> opt_vec3(py::handle h, const std::string& arg) {
    if (h.is_none()) return std::nullopt;
    auto v = h.cast<std::vector<double>>();
    if (v.size() != 3) throw Error(arg + ": expected three numbers (x, y, z)");
    return glm::dvec3(v[0], v[1], v[2]);
}

CellData cell_data_of(const std::string& s) {
    if (s == "average") return CellData::average_to_vertices;
    if (s == "constant") return CellData::constant_per_cell;
    throw Error("cell_data: 'average' or 'constant', not '" + s + "'");
}

/// The library's check with the argument's name in front.
template <class F>
auto naming(const std::string& arg, F&& f) {
    try {
        return f();
    } catch (const Error& e) {
        throw Error(arg + ": " + e.message());
    }
}

std::vector<std::string> strings_of(py::handle h) {
    std::vector<std::string> out;
    if (h.is_none()) return out;
    if (py::isinstance<py::str>(h)) return {h.cast<std::string>()};
    for (auto x : h) out.push_back(str_of(x));
    return out;
}

std::shared_ptr<PyLevel> decimate(const std::shared_ptr<PyScene>& s, const std::string& strategy, py::handle buckets,
                                  py::handle boundaries, py::handle use, py::handle target, py::handle max_error,
                                  py::handle keep, py::handle tolerance, py::handle linear, bool isolated,
                                  const std::string& field_arg, py::handle tf_obj, int threads) {
    auto lv = std::make_shared<PyLevel>();
    lv->owner = s;
    pipeline::LevelRequest& r = lv->request;
    r.strategy = strategy;
    r.buckets = opt_int(buckets);
    if (!boundaries.is_none()) r.boundaries = boundaries.cast<std::vector<double>>();
    if (!use.is_none()) r.use = use.cast<std::vector<int>>();
    r.target = opt_double(target);
    r.max_error = opt_double(max_error);
    r.tolerance = opt_double(tolerance);
    r.linear = opt_double(linear);
    r.isolated = isolated;
    for (const std::string& k : strings_of(keep)) r.keep.push_back(naming("keep", [&] { return parse_region(k); }));
    std::optional<TransferFunction> tf;
    if (!tf_obj.is_none()) tf = transfer_function_from(tf_obj, field_arg);
    r.check("--strategy", tf.has_value());  // the command line's message, word for word
    if (strategy != "tf" && tf) throw Error("tf goes with strategy='tf'");
    lv->field = pipeline::field_for(field_arg, tf ? &*tf : nullptr);
    const std::vector<double> points = tf ? control_point_values(*tf) : std::vector<double>{};
    py::gil_scoped_release nogil;
    std::lock_guard lock(s->mutex);
    const pipeline::ThreadLimit limit(threads);
    pipeline::SessionSetup setup(lv->field);
    lv->level = s->session(setup).decimate(r, points);
    return lv;
}

py::object make_image(ImageBuffer buffer, py::object stats, double normalisation) {
    const int w = buffer.width, h = buffer.height, c = buffer.channels;
    py::object holder = py::cast(std::move(buffer));
    py::object image_type = py::module_::import("polyvol._image").attr("Image");
    py::tuple shape = c == 1 ? py::make_tuple(h, w) : py::make_tuple(h, w, c);
    py::object img = image_type.attr("_from_buffer")(holder, shape, stats, c == 1 ? py::object(py::float_(normalisation)) : py::none());
    return img;
}

py::object render(const std::shared_ptr<PyScene>& s, py::handle tf_obj, py::handle xray, py::handle view_arg,
                  py::handle eye, py::handle centre, py::handle up, double zoom, bool perspective, double fov, double near,
                  py::handle size, py::handle level_obj, const std::string& overlap, py::handle priority,
                  py::handle walls, const std::string& field_arg, const std::string& cell_data, py::handle background,
                  double termination, bool skip_empty, int frames, double orbit, int threads) {
    pipeline::RenderRequest request;
    std::optional<TransferFunction> tf;
    if (tf_obj.is_none() == xray.is_none()) throw Error("render: give tf (colour) or xray=(lo, hi), one of them");
    if (!tf_obj.is_none()) tf = transfer_function_from(tf_obj, field_arg);
    if (!xray.is_none()) {
        auto v = xray.cast<std::vector<double>>();
        if (v.size() != 2) throw Error("xray: needs (lo, hi)");
        if (!(v[1] > v[0])) throw Error("xray: needs lo < hi");
        request.xray = XrayRamp{v[0], v[1]};
    }
    const std::string field = pipeline::field_for(field_arg, tf ? &*tf : nullptr);
    if (tf && !field_arg.empty() && !tf->field().empty() && tf->field() != field_arg)
        throw Error("field " + field_arg + " but the transfer function is for '" + tf->field() + "'");
    if (tf) tf->set_field(field);
    request.tf = tf ? &*tf : nullptr;
    auto v = view_arg.cast<std::vector<double>>();
    if (v.size() != 2) throw Error("view: needs (azimuth, elevation) in degrees");
    request.camera.azimuth = v[0];
    request.camera.elevation = v[1];
    request.camera.zoom = zoom;
    request.camera.perspective = perspective;
    request.camera.fov = fov;
    request.camera.near = near;
    request.camera.eye = opt_vec3(eye, "eye");
    request.camera.centre = opt_vec3(centre, "centre");
    request.camera.up = opt_vec3(up, "up");
    auto wh = size.cast<std::vector<int>>();
    if (wh.size() != 2 || wh[0] < 1 || wh[1] < 1 || wh[0] > 16384 || wh[1] > 16384)
        throw Error("size: needs (width, height), each 1 .. 16384");
    request.width = wh[0];
    request.height = wh[1];
    if (frames < 1) throw Error("frames: must be at least 1");
    request.frames = frames;
    request.orbit = orbit;
    request.options.overlap = naming("overlap", [&] { return parse_overlap_rule(overlap); });
    if (!priority.is_none()) request.options.priority = priority.cast<std::vector<int>>();
    request.options.termination_opacity = termination;
    request.options.skip_empty = skip_empty;
    if (auto bg = opt_vec3(background, "background")) request.options.background = *bg;
    std::shared_ptr<PyLevel> level;
    if (!level_obj.is_none()) {
        level = level_obj.cast<std::shared_ptr<PyLevel>>();
        if (level->owner != s) throw Error("level: the level is of another scene");
    }
    pipeline::SessionSetup setup(field);
    setup.cell_data = cell_data_of(cell_data);
    setup.walls = strings_of(walls);

    // Session::render's frame loop, rendering into pooled pixel vectors that the Images then
    // own: no copy of a frame, no fresh pages (see take_pixels).
    pipeline::RenderResult result;
    std::vector<std::vector<float>> pixels;
    nlohmann::json report;
    {
        py::gil_scoped_release nogil;
        std::lock_guard lock(s->mutex);
        const pipeline::ThreadLimit limit(threads);
        pipeline::check_render_memory(*s->scene, request.width, request.height, frames,
                                      "rendering " + std::to_string(request.width) + " x " + std::to_string(request.height));
        pipeline::Session& session = s->session(setup);
        if (level) session.show(level->level);
        else session.show_all();
        Renderer& rd = session.renderer();
        const Bounds bounds = s->scene->grid_bounds();
        for (int f = 0; f < frames; ++f) {
            check_interrupt();
            const double extra = frames > 1 ? request.orbit * f / frames : 0.0;
            const Camera cam = pipeline::make_camera(bounds, request.camera, request.width, request.height, extra);
            if (request.xray) {
                XrayImage x;
                x.value = take_pixels();
                result.frames.push_back(rd.render_xray(cam, *request.xray, request.options, x));
                result.xray.push_back(std::move(x));
            } else {
                Image c;
                c.rgba = take_pixels();
                result.frames.push_back(rd.render(cam, *request.tf, request.options, c));
                pixels.push_back(std::move(c.rgba));
            }
        }
        if (!result.xray.empty()) result.xray_normalisation = xray_normalisation(result.xray);
        report = pipeline::render_report(session, request, result, level ? &level->request : nullptr,
                                         level ? &level->level : nullptr, 0.0);
    }
    py::object stats = to_python(report);
    std::vector<py::object> images;
    for (XrayImage& x : result.xray)
        images.push_back(make_image(ImageBuffer(std::move(x.value), x.width, x.height, 1), stats, result.xray_normalisation));
    for (std::vector<float>& p : pixels)
        images.push_back(make_image(ImageBuffer(std::move(p), request.width, request.height, 4), stats, 1.0));
    if (frames == 1) return images.front();
    return py::cast(images);
}

py::object error(const std::shared_ptr<PyScene>& s, const std::shared_ptr<PyLevel>& level, int views, int size,
                 py::handle free_stream, double gamma, const std::string& overlap, bool images, int threads) {
    const auto t0 = Clock::now();
    if (level->owner != s) throw Error("level: the level is of another scene");
    pipeline::MetricRequest m;
    m.free_stream = opt_double(free_stream);
    m.gamma = gamma;
    m.views = views;
    m.size = size;
    m.render.overlap = naming("overlap", [&] { return parse_overlap_rule(overlap); });
    pipeline::check_metric_size(views, size);
    nlohmann::json report;
    std::vector<XrayImage> decimated;
    std::vector<XrayImage> reference;
    {
        py::gil_scoped_release nogil;
        std::lock_guard lock(s->mutex);
        const pipeline::ThreadLimit limit(threads);
        pipeline::check_render_memory(*s->scene, size, size, 4 * views,
                                      "the error metric's " + std::to_string(views) + " views at " + std::to_string(size) +
                                          " x " + std::to_string(size));
        pipeline::Session& session = s->session(pipeline::SessionSetup(level->field));
        check_interrupt();
        const XrayError e = session.error(level->level, m, images ? &decimated : nullptr);
        check_interrupt();
        report = pipeline::error_report(session, level->request, level->level, m, e,
                                        std::chrono::duration<double>(Clock::now() - t0).count());
        if (images) {
            reference = session.metric().reference();
        }
    }
    py::object out = to_python(report);
    if (images) {
        py::list full, dec;
        for (XrayImage& x : reference) {
            full.append(make_image(ImageBuffer(std::move(x.value), x.width, x.height, 1), py::none(), 1.0));
        }
        for (XrayImage& x : decimated) {
            dec.append(make_image(ImageBuffer(std::move(x.value), x.width, x.height, 1), py::none(), 1.0));
        }
        out["images_full"] = full;
        out["images_decimated"] = dec;
    }
    return out;
}

}  // namespace

void bind_scene(py::module_& m) {
    py::class_<ImageBuffer>(m, "ImageBuffer", py::buffer_protocol(),
                            "The pixels of a rendered image (float32), owned here; polyvol.Image views them.")
        .def_buffer([](ImageBuffer& b) {
            std::vector<py::ssize_t> shape{b.height, b.width}, strides{static_cast<py::ssize_t>(sizeof(float)) * b.width * b.channels,
                                                                       static_cast<py::ssize_t>(sizeof(float)) * b.channels};
            if (b.channels > 1) shape.push_back(b.channels), strides.push_back(sizeof(float));
            return py::buffer_info(b.data.data(), sizeof(float), py::format_descriptor<float>::format(),
                                   static_cast<py::ssize_t>(shape.size()), shape, strides);
        });

    py::class_<PyLevel, std::shared_ptr<PyLevel>>(m, "Level", R"doc(
One decimation level of a scene: a face and vertex mask per grid (the mesh is not changed), the
bucket boundaries, and how it was reached. A plain value: keep several and render any of them
(scene.render(level=...)) without recomputing.)doc")
        .def_property_readonly(
            "masks",
            [](py::object self) {
                const auto& lv = self.cast<const PyLevel&>();
                py::list l;
                for (const Mask& mk : lv.level.masks) l.append(bool_view(mk.face_active.data(), mk.face_active.size(), self));
                return l;
            },
            "Per grid, a read-only bool view: True for each face kept (grid.faces order).")
        .def_property_readonly(
            "vertex_masks",
            [](py::object self) {
                const auto& lv = self.cast<const PyLevel&>();
                py::list l;
                for (const Mask& mk : lv.level.masks) l.append(bool_view(mk.vertex_active.data(), mk.vertex_active.size(), self));
                return l;
            },
            "Per grid, a read-only bool view: True for each vertex kept.")
        .def_property_readonly("decimation", [](const PyLevel& l) { return l.level.decimation(); },
                               "Fraction of faces removed over all grids, 0..1.")
        .def_property_readonly("vertex_decimation", [](const PyLevel& l) { return l.level.vertex_decimation(); },
                               "Fraction of vertices removed over all grids, 0..1.")
        .def_property_readonly("faces", [](const PyLevel& l) { return l.level.faces(); }, "Faces of all grids.")
        .def_property_readonly("faces_kept", [](const PyLevel& l) { return l.level.faces_kept(); }, "Faces kept, all grids.")
        .def_property_readonly("vertices", [](const PyLevel& l) { return l.level.vertices(); }, "Vertices of all grids.")
        .def_property_readonly("vertices_kept", [](const PyLevel& l) { return l.level.vertices_kept(); }, "Vertices kept, all grids.")
        .def_property_readonly("boundaries", [](const PyLevel& l) { return l.level.boundaries; },
                               "The bucket boundaries (empty for the local baseline).")
        .def_property_readonly("n", [](const PyLevel& l) { return l.level.n; }, "The strategy's N, where it has one.")
        .def_property_readonly("strategy", [](const PyLevel& l) { return l.request.label(); }, "The strategy, '+linear' when relaxed.")
        .def_property_readonly("field", [](const PyLevel& l) { return l.field; }, "The field decimated.")
        .def_property_readonly("seconds", [](const PyLevel& l) { return l.level.seconds; }, "The rule's run time.")
        .def(
            "report",
            [](const PyLevel& l) {
                nlohmann::json j;
                {
                    py::gil_scoped_release nogil;
                    std::lock_guard lock(l.owner->mutex);
                    j = pipeline::decimate_report(l.owner->session(pipeline::SessionSetup(l.field)), l.request, l.level);
                }
                return to_python(j);
            },
            "What `polyvol decimate --json` prints for this level, as a dict.")
        .def(
            "write_kept_faces",
            [](const PyLevel& l, py::handle path) {
                const std::string p = str_of(path);
                py::gil_scoped_release nogil;
                std::lock_guard lock(l.owner->mutex);
                pipeline::write_kept_faces(p, l.owner->session(pipeline::SessionSetup(l.field)).decimation(), l.level);
            },
            py::arg("path"), "The kept faces with the field as polydata (.vtk or .vtp), as `decimate --out` writes them.")
        .def("__repr__", [](const PyLevel& l) {
            return "<polyvol.Level " + l.request.label() + ": " + std::to_string(100.0 * l.level.decimation()) +
                   "% of faces removed>";
        });

    py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene", R"doc(
The grids of one picture (they may overlap) and its opaque surfaces. Scene(grids) copies grids
into a new scene; polyvol.load reads one from files.)doc")
        .def(py::init([](const std::vector<PyGrid>& grids) { return scene_of(grids); }), py::arg("grids"),
             "A scene of copies of these grids (names made unique with ~2, ~3, ...).")
        .def_property_readonly(
            "grids",
            [](const std::shared_ptr<PyScene>& s) {
                std::vector<PyGrid> g;
                for (std::size_t i = 0; i < s->scene->size(); ++i) g.push_back(PyGrid{s, i});
                return g;
            },
            "The grids, in scene order (each a view into this scene).")
        .def("__len__", [](const PyScene& s) { return s.scene->size(); })
        .def(
            "__getitem__",
            [](const std::shared_ptr<PyScene>& s, py::handle key) {
                if (py::isinstance<py::str>(key)) {
                    const std::string name = key.cast<std::string>();
                    const Grid& g = s->scene->grid(name);  // throws listing the names
                    return PyGrid{s, static_cast<std::size_t>(&g - s->scene->grids().data())};
                }
                auto i = key.cast<long>();
                const auto n = static_cast<long>(s->scene->size());
                if (i < 0) i += n;
                if (i < 0 || i >= n) throw py::index_error("grid index out of range");
                return PyGrid{s, static_cast<std::size_t>(i)};
            },
            "A grid by index or name.")
        .def_property_readonly("surfaces", [](const PyScene& s) { return s.scene->surfaces().size(); },
                               "How many opaque surfaces the scene has.")
        .def_property_readonly("bounds",
                               [](const PyScene& s) {
                                   const Bounds b = s.scene->grid_bounds();
                                   return py::make_tuple(py::make_tuple(b.min.x, b.min.y, b.min.z),
                                                         py::make_tuple(b.max.x, b.max.y, b.max.z));
                               },
                               "((xmin, ymin, zmin), (xmax, ymax, zmax)) around every grid.")
        .def_property_readonly("sessions_built", [](const PyScene& s) { return s.sessions_built; },
                               "How many renderer and decimation set-ups the scene has built (one per field, and again "
                               "after a field changed).")
        .def(
            "info",
            [](PyScene& s) {
                nlohmann::json j;
                {
                    py::gil_scoped_release nogil;
                    std::lock_guard lock(s.mutex);
                    j = pipeline::info_report(*s.scene);
                }
                return to_python(j);
            },
            "What `polyvol info --json` prints for this scene, as a dict.")
        .def("decimate", &decimate, py::arg("strategy"), py::kw_only(), py::arg("buckets") = py::none(),
             py::arg("boundaries") = py::none(), py::arg("use") = py::none(), py::arg("target") = py::none(),
             py::arg("max_error") = py::none(), py::arg("keep") = py::none(), py::arg("tolerance") = py::none(),
             py::arg("linear") = py::none(), py::arg("isolated") = false,
             py::arg("field") = "", py::arg("tf") = py::none(), py::arg("threads") = 0,
             R"doc(
A decimation level (the paper's rule; polyvol decimate's options).

strategy: uniform-range, uniform-histogram, curvature, features, tf, user, local or auto. buckets: N;
target: wanted fraction of faces removed (searches N); max_error: with auto instead of target, the
most faces removed whose judged error is at most this; boundaries: the user strategy's; use:
indices of the boundaries kept; keep: regions kept whole, "box:x0,y0,z0,x1,y1,z1" or
"sphere:cx,cy,cz,r" (optionally "GRID@" first); tolerance: the local baseline's; linear: polyvol's
linear relaxation; isolated: with linear or local, no two neighbours both go by the plane fit;
field: default the tf's, else density; tf: for strategy 'tf'.)doc")
        .def("render", &render, py::kw_only(), py::arg("tf") = py::none(), py::arg("xray") = py::none(),
             py::arg("view") = py::make_tuple(30.0, 20.0), py::arg("eye") = py::none(), py::arg("centre") = py::none(),
             py::arg("up") = py::none(), py::arg("zoom") = 1.0, py::arg("perspective") = false, py::arg("fov") = 30.0,
             py::arg("near") = 0.0, py::arg("size") = py::make_tuple(500, 500), py::arg("level") = py::none(),
             py::arg("overlap") = "average", py::arg("priority") = py::none(), py::arg("walls") = py::none(),
             py::arg("field") = "", py::arg("cell_data") = "average", py::arg("background") = py::none(),
             py::arg("termination") = 0.998, py::arg("skip_empty") = true, py::arg("frames") = 1,
             py::arg("orbit") = 360.0, py::arg("threads") = 0,
             R"doc(
Render the scene (polyvol render's options) -> polyvol.Image.

tf: a TransferFunction, a JSON file name or a dict (colour: H x W x 4 float32, rgb over the
background and alpha); or xray=(lo, hi): the x-ray integral of a grey ramp (H x W float32, in grid
units; image.normalisation is what `render --out x.pfm` divides by). view=(azimuth, elevation)
degrees around the centre, or eye/centre/up; size=(width, height); level: a Level to draw (default
every face); overlap: average, sum or priority; walls: specs such as "k=1"; frames > 1: a list of
images round an orbit of `orbit` degrees. image.stats is what `render --json` prints. The GIL is
released while rendering; Ctrl-C stops between frames.)doc")
        .def("error", &error, py::arg("level"), py::kw_only(), py::arg("views") = 16, py::arg("size") = 500,
             py::arg("free_stream") = py::none(), py::arg("gamma") = 1.4, py::arg("overlap") = "average",
             py::arg("images") = false, py::arg("threads") = 0,
             R"doc(
The paper's image-based error of a level against the full scene -> dict (what `polyvol error
--json` prints): "error", "views" (per image pair: direction, ramp, error, mse, psnr, ssim), ...
With images=True also "images_full" and "images_decimated" (x-ray Images, view-major).)doc")
        .def(
            "write",
            [](PyScene& s, py::handle path, py::handle format) {
                const std::string p = str_of(path);
                std::optional<FileFormat> f =
                    format.is_none() ? format_from_extension(p) : format_from_name(format.cast<std::string>());
                if (!f) throw Error("cannot tell the output format from the extension; give format", p);
                py::gil_scoped_release nogil;
                std::lock_guard lock(s.mutex);
                write_scene(*s.scene, p, *f);
            },
            py::arg("path"), py::arg("format") = py::none(), "Writes the scene (several grids: .vtm or PLOT3D).")
        .def("__repr__", [](const PyScene& s) {
            std::string r = "<polyvol.Scene of " + std::to_string(s.scene->size()) + " grid(s):";
            for (const Grid& g : s.scene->grids()) r += " '" + g.name + "'";
            return r + ">";
        });

    m.def("load", &load, R"doc(
load(*specs, **options) -> Scene: every spec read into one scene, as the command line reads them.

A spec is a mesh file, '+' before its data files: "grid.xyz+grid.q", "mesh.vtu". Options:
format ('plot3d', 'vtk', 'vtu', ...), the PLOT3D layout when detection cannot tell: endian
('little'/'big'), records, multi_grid, iblank, ascii (bools), real_bytes (4/8), gamma (1.4),
function_names; tetrahedra=True splits curvilinear blocks into 5 tetrahedra a hexahedron.)doc");
    m.def(
        "info",
        [](py::args specs, py::kwargs kwargs) {
            std::shared_ptr<PyScene> s = load(specs, kwargs);
            nlohmann::json j;
            {
                py::gil_scoped_release nogil;
                j = pipeline::info_report(*s->scene);
            }
            return to_python(j);
        },
        "info(*specs, **options) -> dict: what `polyvol info --json` prints (load's options).");
}

}  // namespace polyvol::python
