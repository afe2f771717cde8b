// SPDX-License-Identifier: MIT
// polyvol serve: load a scene once and explore it in a browser (the web viewer). Prints the
// URL with its access token, then serves until Ctrl-C.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/budget.hpp"
#include "polyvol/viewer.hpp"
#include "option_checks.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

struct ServeArgs {
    SceneOptions scene;
    std::string tf;
    std::string field;
    double opacity_unit = 1.0;
    std::string bind = "127.0.0.1";
    int port = 8080;
    std::string token;
    std::string budget = "50ms";
    std::string still_after = "300ms";
    int max_clients = 8;
    std::vector<std::string> walls;
    bool tetrahedra = false;
    int threads = 0;
    bool json = false;
};

void run(const ServeArgs& a, const CLI::App& cmd) {
    viewer::ServeOptions o;
    o.bind = a.bind;
    if (a.port < 0 || a.port > 65535) throw Error("--port must be 0..65535 (0: any free port)");
    o.port = static_cast<unsigned short>(a.port);
    o.token = a.token;
    o.budget_seconds = naming_option("--budget", [&] { return pipeline::parse_duration_seconds(a.budget); });
    o.still_after_seconds = a.still_after == "0" ? 0.0
                                                 : naming_option("--still-after", [&] {
                                                       return pipeline::parse_duration_seconds(a.still_after);
                                                   });
    o.max_clients = a.max_clients;
    o.field = a.field;
    o.walls = a.walls;
    o.opacity_unit = a.opacity_unit;
    o.inputs = a.scene.inputs;
    if (!a.tf.empty()) {
        std::ifstream in(a.tf, std::ios::binary);
        if (!in) throw Error("cannot read the transfer function", a.tf);
        std::ostringstream text;
        text << in.rdbuf();
        o.tf_json = text.str();
        (void)read_transfer_function(a.tf);  // its errors name the file
    }
    refuse_if_given(cmd, "--opacity-unit", a.tf.empty() || !is_paraview_colour_map(a.tf),
                    "is for a ParaView colour map given with --tf; polyvol JSON gives its own \"opacity_unit_length\"");
    viewer::check(o);
    const pipeline::ThreadLimit threads(a.threads);
    auto scene = std::make_shared<Scene>(pipeline::load_grids(a.scene.request(a.tetrahedra)));
    (void)pipeline::wall_flags(*scene, a.walls);  // a wall on no block fails now, not in the first tab
    viewer::Server server(std::move(scene), o);
    if (a.json) {
        std::cout << nlohmann::json{{"url", server.url()}, {"port", server.port()}, {"bind", a.bind}}.dump() << std::endl;
    } else {
        std::cout << "polyvol serve: " << server.url() << "\n";
        if (a.bind == "127.0.0.1" || a.bind == "::1")
            std::cout << "  from another machine: ssh -L " << server.port() << ":localhost:" << server.port()
                      << " THIS_HOST, then open the URL there\n";
        std::cout << "  Ctrl-C stops" << std::endl;
    }
    server.run(true);
    if (!a.json) std::cout << "polyvol serve: stopped" << std::endl;
}

}  // namespace

void add_serve_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("serve", "Explore a scene in a web browser: orbit, transfer function, live decimation");
    auto a = std::make_shared<ServeArgs>();
    a->scene.add_to(*cmd);
    cmd->add_option("--tf", a->tf, "First transfer function: polyvol JSON or ParaView colour map JSON");
    cmd->add_option("--field", a->field, "Field shown first (default: the transfer function's, else density)");
    cmd->add_option("--opacity-unit", a->opacity_unit, "Grid units over which a ParaView opacity is reached")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--bind", a->bind, "Address to listen on (default 127.0.0.1: this machine only)");
    cmd->add_option("--port", a->port, "Port (0: any free one; the URL says which)");
    cmd->add_option("--token", a->token, "Access token (default: 32 random hex digits)");
    cmd->add_option("--budget", a->budget, "Frame time aimed at while the view moves (e.g. 50ms)");
    cmd->add_option("--still-after", a->still_after,
                    "Redraw at full quality when the view has not moved for this long (0: only on release)");
    cmd->add_option("--max-clients", a->max_clients, "Browser tabs at once");
    cmd->add_option("--wall", a->walls, "Opaque block face, e.g. k=1 (as render --wall); repeatable");
    cmd->add_flag("--tetrahedra", a->tetrahedra, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_option("--threads", a->threads, "Render threads (default: all cores)")->check(CLI::PositiveNumber);
    cmd->add_flag("--json", a->json, "Print {\"url\", \"port\"} as one JSON line when listening");
    cmd->callback([a, cmd] { run(*a, *cmd); });
}

}  // namespace polyvol::cli
