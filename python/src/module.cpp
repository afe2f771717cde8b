// SPDX-License-Identifier: MIT
// polyvol._core: the extension module under the `polyvol` package. Errors of the library
// (polyvol::Error) become polyvol.Error, a ValueError with the message the command line
// prints after "polyvol: "; Ctrl-C seen by a progress callback becomes KeyboardInterrupt.
#include <new>

#include "bindings.hpp"

namespace polyvol::python {

pipeline::Progress interrupt_check() {
    return [](std::size_t, std::size_t) { check_interrupt(); };
}

void check_interrupt() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
        PyErr_Clear();  // raised again as KeyboardInterrupt once the work has unwound
        throw Interrupted{};
    }
}

}  // namespace polyvol::python

PYBIND11_MODULE(_core, m) {
    using namespace polyvol::python;
    m.doc() = "polyvol's extension module; use the `polyvol` package, which re-exports it.";
    static py::exception<polyvol::Error> error(m, "Error", PyExc_ValueError);
    error.doc() = "A polyvol error: the message names the file and position, or the argument, at fault.";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const polyvol::Error& e) {
            error(e.what());
        } catch (const Interrupted&) {
            PyErr_SetNone(PyExc_KeyboardInterrupt);
        }
    });
    bind_transfer_function(m);
    bind_grid(m);
    bind_scene(m);
    bind_files(m);
}
