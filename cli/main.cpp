// SPDX-License-Identifier: MIT
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "memory_option.hpp"
#include "polyvol/mesh/error.hpp"

int main(int argc, char** argv) {
    CLI::App app{"polyvol: convert, decimate and render irregular CFD volumes"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "polyvol 0.1.0");
    polyvol::cli::add_memory_option(app);
    polyvol::cli::add_info_command(app);
    polyvol::cli::add_convert_command(app);
    polyvol::cli::add_decimate_command(app);
    polyvol::cli::add_render_command(app);
    polyvol::cli::add_tetrahedralize_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 exits 0 for --help; option errors become exit code 2 like every other failure.
        const int rc = app.exit(e);
        return rc == 0 ? 0 : 2;
    } catch (const polyvol::Error& e) {
        std::fprintf(stderr, "polyvol: %s\n", e.what());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "polyvol: out of memory\n");
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "polyvol: internal error: %s\n", e.what());
        return 3;
    }
    return 0;
}
