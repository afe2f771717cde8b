// SPDX-License-Identifier: MIT
#pragma once
/// Notes: what a reader or writer set aside, converted or could not keep, one line each.
///
/// Nothing is dropped without a note. By default each note is printed on stderr as
/// "polyvol: FILE: TEXT"; a front end that also reports them elsewhere (a command's --json)
/// installs a handler for as long as it runs (`ScopedNoteHandler`). Readers may run on
/// worker threads: the handler is called under a lock, one note at a time.
#include <functional>
#include <string>

namespace polyvol {

struct Note {
    std::string file;  ///< the file the note is about
    std::string text;  ///< one line, without the file
};

using NoteHandler = std::function<void(const Note&)>;

/// Passes a note to the handler installed (stderr by default).
void note(std::string file, std::string text);

/// Prints a note on stderr as "polyvol: FILE: TEXT" (the default handler).
void print_note(const Note& n);

/// Installs `handler` (null: the default) and returns the one it replaces.
NoteHandler set_note_handler(NoteHandler handler);

/// Installs a handler for its lifetime, then puts the previous one back.
class ScopedNoteHandler {
public:
    explicit ScopedNoteHandler(NoteHandler handler) : previous_(set_note_handler(std::move(handler))) {}
    ~ScopedNoteHandler() { set_note_handler(std::move(previous_)); }
    ScopedNoteHandler(const ScopedNoteHandler&) = delete;
    ScopedNoteHandler& operator=(const ScopedNoteHandler&) = delete;

private:
    NoteHandler previous_;
};

}  // namespace polyvol
