// SPDX-License-Identifier: MIT
#pragma once
// A shared library opened by its soname when a reader first needs it, not linked: CGNS and
// Exodus II bring HDF5, netCDF, MPI, curl and GnuTLS (50 of the 63 shared libraries the
// command loaded), and mapping them took most of every command's start-up for formats most
// runs never read (BENCHMARKS.md, CGNS to VTK: the start-up table).

#include <dlfcn.h>

#include <string>

namespace polyvol::detail {

class SharedLibrary {
public:
    /// Opens `soname` (RTLD_LOCAL: its symbols serve only the pointers bound from it). It is
    /// never closed; a process that read one such file is likely to read another.
    SharedLibrary(const char* soname, const char* package) : soname_(soname) {
        handle_ = ::dlopen(soname, RTLD_NOW | RTLD_LOCAL);
        if (!handle_) {
            const char* why = ::dlerror();
            error_ = std::string("needs ") + soname + " (Debian package " + package + "): " + (why ? why : "cannot load it");
        }
    }
    /// Points `fn` at the library's function `name`, whose type the library's header gives
    /// (decltype(&::name)), so a call through it is checked as a direct call would be.
    template <typename Fn>
    void bind(Fn& fn, const char* name) {
        fn = handle_ ? reinterpret_cast<Fn>(::dlsym(handle_, name)) : nullptr;
        if (!fn && error_.empty()) error_ = std::string(soname_) + " has no function " + name;
    }
    /// Why the library cannot be used (it did not load, or a bound function is missing);
    /// empty when it can.
    const std::string& error() const { return error_; }

private:
    const char* soname_;
    void* handle_ = nullptr;
    std::string error_;
};

}  // namespace polyvol::detail
