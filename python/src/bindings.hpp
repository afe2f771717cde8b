// SPDX-License-Identifier: MIT
#pragma once
/// The objects the Python module hands out and the helpers its binding files share.
///
/// Ownership: a PyScene owns one polyvol::Scene through a shared_ptr; a Python Grid is that
/// scene plus an index (Grid.from_arrays makes a scene of one grid), so every numpy view of
/// a grid's arrays keeps its scene alive through the Grid object that is the view's base.
/// Sessions (the pipeline's renderer and prepared decimation for one field) are built per
/// field on first use and dropped when a field they cached was written through a view.
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "polyvol/pipeline.hpp"

namespace polyvol::python {

namespace py = pybind11;

/// Ctrl-C seen by a progress callback: unwinds the library's work, becomes KeyboardInterrupt.
struct Interrupted {};

/// A pipeline::Progress that checks for Ctrl-C (with the GIL) each time it is called.
pipeline::Progress interrupt_check();
/// Throws Interrupted when a signal is pending; the caller holds no GIL.
void check_interrupt();

class PyScene {
public:
    explicit PyScene(Scene s) : scene(std::make_shared<Scene>(std::move(s))) {}

    std::shared_ptr<Scene> scene;
    /// Serialises the library's work on this scene (the GIL is released during it).
    std::mutex mutex;
    /// Set once a writable field view was handed out: sessions then check their field.
    bool writable_views = false;

    /// The session for a field, cell-data rule and walls (created, or rebuilt when its field
    /// changed through a writable view). Call with `mutex` held.
    pipeline::Session& session(const pipeline::SessionSetup& setup);
    /// How many sessions this scene has built (for tests: switching levels builds none).
    std::size_t sessions_built = 0;

private:
    struct Cached {
        std::string key;
        std::unique_ptr<pipeline::Session> session;
        std::uint64_t fingerprint = 0;
    };
    std::uint64_t fingerprint(const std::string& field) const;
    std::vector<Cached> sessions_;
};

struct PyGrid {
    std::shared_ptr<PyScene> owner;
    std::size_t index = 0;
    Grid& grid() const { return owner->scene->grids()[index]; }
};

struct PyLevel {
    std::shared_ptr<PyScene> owner;
    pipeline::Level level;
    pipeline::LevelRequest request;
    std::string field;
};

/// Pixel vectors of images that are gone, kept for the next render: a fresh 4 MB frame costs
/// about a thousand page faults (20 us each on this project's machine), a reused one none.
std::vector<float> take_pixels();
void give_back_pixels(std::vector<float> pixels);

/// Rendered pixels moved out of the renderer's image; numpy views them (buffer protocol).
struct ImageBuffer {
    ImageBuffer() = default;
    ImageBuffer(std::vector<float> pixels, int w, int h, int c) : data(std::move(pixels)), width(w), height(h), channels(c) {}
    ImageBuffer(ImageBuffer&&) = default;
    ImageBuffer& operator=(ImageBuffer&&) = default;
    ~ImageBuffer() { give_back_pixels(std::move(data)); }

    std::vector<float> data;
    int width = 0, height = 0, channels = 1;
};

// ----------------------------------------------------------------------------- arrays

/// A numpy view of `data` (no copy) whose base is `base`; read-only unless `writable`.
template <class T>
py::array view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides, py::handle base,
               bool writable) {
    py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, base);
    if (!writable) a.attr("flags").attr("writeable") = false;
    return a;
}
/// A view of unsigned bytes 0/1 as numpy bool.
py::array bool_view(const std::uint8_t* data, std::size_t n, py::handle base);

/// An (n, 3) array of reals as positions. Throws polyvol::Error naming `arg` for another
/// shape or dtype.
std::vector<glm::dvec3> points_from(py::handle obj, const std::string& arg);
/// A 1-D or (n, k) integer array as indices below `limit`, row-major; `shape` receives
/// (rows, columns). Throws polyvol::Error naming `arg`.
std::vector<Index> indices_from(py::handle obj, const std::string& arg, std::size_t limit, int ndim,
                                std::size_t columns, std::size_t* rows);
/// A field array of `n` entries into a property set: (n,) reals -> double, (n, 3) reals ->
/// vector, (n,) int32 -> int32. Throws polyvol::Error naming `arg`.
void add_field(PropertySet& set, const std::string& name, py::handle obj, const std::string& arg);
/// The numpy view of one property (writable for fields of a grid).
py::array property_view(const PropertyArray& array, py::handle base, bool writable);

// ------------------------------------------------------------------------ conversions

std::string str_of(py::handle h);
/// LoadOptions from keyword arguments (format, endian, records, real_bytes, iblank,
/// multi_grid, ascii, gamma, function_names); other keys are an error naming them.
LoadOptions load_options_from(const py::dict& kwargs, const std::vector<std::string>& also_allowed = {});
/// The transfer function of a TransferFunction, a file name or a dict of polyvol's JSON.
TransferFunction transfer_function_from(py::handle obj, const std::string& field);
/// A Python object from JSON.
py::object to_python(const nlohmann::json& j);
nlohmann::json to_json(py::handle h);

// ---------------------------------------------------------------------------- bindings

void bind_grid(py::module_& m);
void bind_scene(py::module_& m);
void bind_transfer_function(py::module_& m);
void bind_files(py::module_& m);

}  // namespace polyvol::python
