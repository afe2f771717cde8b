// SPDX-License-Identifier: MIT
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {
std::optional<bool> yes_no(const std::string& v) {
    if (v.empty()) return std::nullopt;
    return v == "yes";
}
}  // namespace

void SceneOptions::add_to(CLI::App& cmd, bool with_inputs) {
    if (with_inputs)
        cmd.add_option("inputs", inputs,
                       "Scene files; a PLOT3D grid names its Q and function files after '+': "
                       "grid.xyz+grid.q")
            ->required();
    std::vector<std::string> names(format_names().begin(), format_names().end());
    cmd.add_option("--from", format, "Force the input format (detected from the extension otherwise)")
        ->check(CLI::IsMember(names));
    auto* g = cmd.add_option_group("PLOT3D layout", "Force what detection cannot tell");
    g->add_option("--endian", endian, "Byte order")->check(CLI::IsMember({"little", "big"}));
    g->add_option("--records", records, "Fortran record markers")->check(CLI::IsMember({"yes", "no"}));
    g->add_option("--real-bytes", real_bytes, "4 (float32) or 8 (float64)")->check(CLI::IsMember({4, 8}));
    g->add_option("--iblank", iblank, "IBLANK array present")->check(CLI::IsMember({"yes", "no"}));
    g->add_option("--multi-grid", multi_grid, "Grid-count header present")->check(CLI::IsMember({"yes", "no"}));
    g->add_flag("--ascii", ascii, "Text PLOT3D files");
    g->add_option("--gamma", gamma, "Ratio of specific heats for pressure and Mach number")
        ->check(CLI::Range(1.0001, 10.0));
    cmd.add_option("--time", time, "Time to read from an OpenFOAM case or Exodus file: 'latest' (default) or a value");
}

LoadOptions SceneOptions::load_options() const {
    LoadOptions o;
    if (!format.empty()) o.format = format_from_name(format);
    if (!endian.empty()) o.plot3d.endian = endian == "big" ? Endian::big : Endian::little;
    o.plot3d.fortran_records = yes_no(records);
    if (real_bytes) o.plot3d.real_bytes = real_bytes;
    o.plot3d.iblank = yes_no(iblank);
    o.plot3d.multi_grid = yes_no(multi_grid);
    if (ascii) o.plot3d.ascii = true;
    o.plot3d.gamma = gamma;
    o.time = time;
    return o;
}

pipeline::SceneRequest SceneOptions::request(bool tetrahedra) const {
    return {inputs, load_options(), tetrahedra};
}

}  // namespace polyvol::cli
