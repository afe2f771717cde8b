// SPDX-License-Identifier: MIT
#include "polyvol/convert/notes.hpp"

#include <cstdio>
#include <mutex>

namespace polyvol {

namespace {

std::mutex& handler_mutex() {
    static std::mutex m;
    return m;
}

NoteHandler& installed_handler() {
    static NoteHandler h;
    return h;
}

}  // namespace

void print_note(const Note& n) { std::fprintf(stderr, "polyvol: %s: %s\n", n.file.c_str(), n.text.c_str()); }

void note(std::string file, std::string text) {
    const Note n{std::move(file), std::move(text)};
    const std::lock_guard<std::mutex> lock(handler_mutex());
    if (installed_handler()) installed_handler()(n);
    else print_note(n);
}

NoteHandler set_note_handler(NoteHandler handler) {
    const std::lock_guard<std::mutex> lock(handler_mutex());
    NoteHandler previous = std::move(installed_handler());
    installed_handler() = std::move(handler);
    return previous;
}

}  // namespace polyvol
