// SPDX-License-Identifier: MIT
#pragma once
/// polyvol::viewer — `polyvol serve`: the web viewer. An HTTP and WebSocket server
/// (Boost.Beast) that serves one page shipped inside the program and streams frames of the
/// pipeline's renderer to it: JPEG while the view moves, at the decimation level and
/// resolution the frame budget predicts to fit; lossless PNG when it stops. Each browser tab
/// has its own view, settings, levels and renderer over the one scene, on its own render
/// thread; the network thread never waits for a render, and a camera message that arrives
/// while another waits replaces it (the older is answered "dropped").
///
/// Security: binds 127.0.0.1 unless told otherwise; every HTTP request and WebSocket upgrade
/// must carry the access token (query `token=` or the cookie the page sets), else 403; no
/// message names a file on the server (transfer functions arrive as content); messages are
/// capped in size; a malformed message is answered with an error and the tab goes on.
///
/// The protocol is described in viewer/README.md.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "polyvol/mesh/scene.hpp"

namespace polyvol::viewer {

struct ServeOptions {
    std::string bind = "127.0.0.1";
    unsigned short port = 8080;       ///< 0: any free port (port() tells which)
    std::string token;                ///< empty: 32 random hex digits
    double budget_seconds = 0.05;     ///< frame time aimed at while the view moves
    double still_after_seconds = 0.3; ///< a moving view with no successor this long is redrawn still (0: only on release)
    std::size_t max_message_bytes = std::size_t{1} << 20;  ///< larger messages get an error
    int max_clients = 8;              ///< tabs at once; more get 503
    int max_image_side = 4096;        ///< pixels, for views and screenshots
    /// The first transfer function of every tab: its JSON text (polyvol or ParaView), "" for
    /// a default over the field's range.
    std::string tf_json;
    double opacity_unit = 1.0;
    std::string field;                ///< "" : the transfer function's, else density
    std::vector<std::string> walls;   ///< wall specs, as render --wall
    std::vector<std::string> inputs;  ///< the specs loaded, for the render command the page shows
};

/// The options checked: throws polyvol::Error naming the option.
void check(const ServeOptions& options);

class Server {
public:
    /// Binds and listens (throws polyvol::Error when the address or port cannot be had).
    Server(std::shared_ptr<Scene> scene, ServeOptions options);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    unsigned short port() const;
    const std::string& token() const;
    /// http://BIND:PORT/?token=TOKEN
    std::string url() const;
    /// Serves until stop() (or SIGINT / SIGTERM when `handle_signals`).
    void run(bool handle_signals = false);
    /// Thread-safe; run() returns once every connection is closed and every tab's thread joined.
    void stop();
    /// Tabs open now (their state freed when they close).
    std::size_t tabs() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace polyvol::viewer
