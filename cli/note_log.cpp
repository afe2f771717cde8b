// SPDX-License-Identifier: MIT
#include "note_log.hpp"

#include <vector>

#include "polyvol/convert/notes.hpp"

namespace polyvol::cli {

namespace {

std::vector<Note>& kept_notes() {
    static std::vector<Note> notes;
    return notes;
}

}  // namespace

void start_note_log() {
    // The handler runs under the notes' lock, so worker threads append one at a time.
    set_note_handler([](const Note& n) {
        print_note(n);
        kept_notes().push_back(n);
    });
}

nlohmann::json notes_json() {
    nlohmann::json j = nlohmann::json::array();
    for (const Note& n : kept_notes()) j.push_back({{"file", n.file}, {"text", n.text}});
    return j;
}

}  // namespace polyvol::cli
