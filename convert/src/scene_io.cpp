// SPDX-License-Identifier: MIT
#include "polyvol/convert/scene_io.hpp"

#include <algorithm>
#include <filesystem>

namespace polyvol {

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

std::vector<std::string> split_spec(const std::string& spec) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t plus = spec.find('+', start);
        parts.push_back(spec.substr(start, plus - start));
        if (plus == std::string::npos) break;
        start = plus + 1;
    }
    for (const auto& p : parts)
        if (p.empty()) throw Error("input '" + spec + "': empty file name in a '+'-joined spec");
    return parts;
}

bool is_function_file(const std::string& path) {
    const std::string ext = lower_extension(path);
    return ext == ".f" || ext == ".fun" || ext == ".func";
}

}  // namespace

std::optional<FileFormat> format_from_extension(const std::string& path) {
    static const char* plot3d_ext[] = {".xyz", ".x", ".g", ".grd", ".p3d", ".bin", ".q", ".f", ".fun"};
    const std::string ext = lower_extension(path);
    for (const char* e : plot3d_ext)
        if (ext == e) return FileFormat::plot3d;
    return std::nullopt;
}

Scene load_scene(std::span<const std::string> specs, const LoadOptions& options) {
    Scene scene;
    for (const std::string& spec : specs) {
        const auto parts = split_spec(spec);
        const std::string& main_file = parts[0];
        const auto format = options.format ? options.format : format_from_extension(main_file);
        if (!format)
            throw Error("unknown file format (by extension); force one with --format", main_file);
        switch (*format) {
            case FileFormat::plot3d: {
                std::string q;
                std::vector<std::string> functions;
                for (std::size_t i = 1; i < parts.size(); ++i) {
                    if (is_function_file(parts[i])) functions.push_back(parts[i]);
                    else if (q.empty()) q = parts[i];
                    else throw Error("a PLOT3D grid takes one Q file; a second one is given", parts[i]);
                }
                for (Grid& g : read_plot3d(main_file, q, functions, options.plot3d)) scene.add(std::move(g));
                break;
            }
        }
    }
    return scene;
}

}  // namespace polyvol
