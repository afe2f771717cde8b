// SPDX-License-Identifier: MIT
#include <algorithm>
#include "polyvol/convert/notes.hpp"
#include <filesystem>

#include "byte_buffer.hpp"

namespace polyvol::detail {

std::string file_stem(const std::string& path) {
    return std::filesystem::path(path).stem().string();
}

void note_quadratic_cells(const std::string& file, std::size_t count) {
    if (count == 0) return;
    note(file, std::to_string(count) + " quadratic cells read by their corner vertices only");
}

bool field_selected(std::span<const std::string> fields, std::string_view name) {
    return fields.empty() || std::find(fields.begin(), fields.end(), name) != fields.end();
}

}  // namespace polyvol::detail
