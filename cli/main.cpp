// SPDX-License-Identifier: MIT
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>

#ifdef __linux__
#include <unistd.h>
#endif

#include "commands.hpp"
#include "memory_option.hpp"
#include "note_log.hpp"
#include "polyvol/mesh/error.hpp"

namespace {

/// glibc's malloc backs its heap and large blocks with transparent huge pages only when the
/// tunable glibc.malloc.hugetlb=1 is set as the process starts, and the kernel gives huge
/// pages to those who ask only (THP mode "madvise", the Debian default). Faulting fresh
/// memory in 4 KiB pages is a large part of loading and rendering a scene on virtual
/// machines (measured here: 20 us a page, against 0.3 to 0.5 us a page in huge pages;
/// rendering the tetrahedral blunt fin once, 0.36 -> 0.25 s). So the command runs itself
/// again, once, with the tunable. POLYVOL_HUGE_PAGES=0, or GLIBC_TUNABLES already naming
/// the tunable, leaves the process as it is; so does any failure to re-execute.
void reexec_with_huge_page_malloc(char** argv) {
#if defined(__linux__) && defined(__GLIBC__)
    if (const char* off = std::getenv("POLYVOL_HUGE_PAGES"); off && std::strcmp(off, "0") == 0) return;
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
    std::string mode;
    std::getline(std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled"), mode);
    if (mode.find("[madvise]") == std::string::npos) return;  // "always": no need; "never": no use
    std::string value = tunables && *tunables ? std::string(tunables) + ":" : std::string();
    value += "glibc.malloc.hugetlb=1";
    if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
    ::execv("/proc/self/exe", argv);
    // Still here: carry on without (and do not leave the half-set tunable for children).
    if (tunables) ::setenv("GLIBC_TUNABLES", tunables, 1);
    else ::unsetenv("GLIBC_TUNABLES");
#else
    (void)argv;
#endif
}

/// A multi-value option takes one token each time it is given: its values are separated by
/// commas (--view 30,20) and a repeatable one is repeated (--keep A --keep B). CLI11 would
/// otherwise let it take every following token, so `--keep box:... SPEC` swallowed the
/// input spec and `--xray 0 5 SPEC` read the spec as a number. Applied to every command's
/// options (and their groups), so a new option follows the rule without being told.
void one_token_per_use(CLI::App& app) {
    for (CLI::Option* opt : app.get_options())
        if (opt->nonpositional() && opt->get_items_expected_max() > 1) opt->allow_extra_args(false);
    for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) one_token_per_use(*sub);
}

/// The first word that is not an option (nor --max-memory's value) must name a command;
/// CLI11 would say only "A subcommand is required".
void check_command_name(CLI::App& app, int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--max-memory") {
            ++i;
            continue;
        }
        if (arg.starts_with("-")) continue;
        std::string names;
        for (const CLI::App* sub : app.get_subcommands([](const CLI::App* s) { return !s->get_name().empty(); })) {
            if (sub->get_name() == arg) return;
            names += (names.empty() ? "" : ", ") + sub->get_name();
        }
        throw polyvol::Error("unknown command '" + arg + "'; the commands are: " + names);
    }
}

}  // namespace

int main(int argc, char** argv) {
    reexec_with_huge_page_malloc(argv);
    polyvol::cli::start_note_log();
    CLI::App app{"polyvol: convert, decimate and render irregular CFD volumes"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "polyvol 0.1.0");
    polyvol::cli::add_memory_option(app);
    polyvol::cli::add_info_command(app);
    polyvol::cli::add_convert_command(app);
    polyvol::cli::add_decimate_command(app);
    polyvol::cli::add_render_command(app);
    polyvol::cli::add_error_command(app);
    polyvol::cli::add_bench_command(app);
    polyvol::cli::add_tetrahedralize_command(app);
    polyvol::cli::add_serve_command(app);
    one_token_per_use(app);
    try {
        check_command_name(app, argc, argv);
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
