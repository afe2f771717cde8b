// SPDX-License-Identifier: MIT
#pragma once
// One browser tab's view: its settings, levels, budget and renderer, and the thread that
// renders for it. Messages arrive from the network thread (on_message never blocks on a
// render); replies leave through the Send callback, which the connection queues.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/budget.hpp"
#include "polyvol/viewer.hpp"

namespace polyvol::viewer {

/// A message out: text (JSON) or binary (a frame: 4-byte little-endian header length, the
/// header JSON, the image file).
struct Outgoing {
    std::string data;
    bool binary = false;
    bool frame = false;  ///< a frame the connection may drop when the client falls behind
};
using Send = std::function<void(Outgoing)>;

/// What every tab shares: the scene and the lock that serialises decimation (building a
/// level's neighbour lists writes to the scene's grids).
struct SharedScene {
    std::shared_ptr<Scene> scene;
    std::mutex decimate_mutex;
    ServeOptions options;
    std::vector<std::string> fields;  ///< fields every grid has, numeric
};

/// A view request: an orbit (azimuth, elevation, zoom) around the scene's centre, panned in
/// the image plane by (pan_x, pan_y) view heights.
struct ViewRequest {
    std::int64_t id = 0;
    double azimuth = 30.0, elevation = 20.0, zoom = 1.0;
    double pan_x = 0.0, pan_y = 0.0;
    bool perspective = false;
    double fov = 30.0;
    int width = 500, height = 500;
    bool moving = false;
    std::chrono::steady_clock::time_point received;
};

/// The camera of a view at `scale` of its size: explicit eye, centre and up (what the page
/// reports, so `polyvol render --eye --centre --up --zoom` draws the same frame).
pipeline::CameraRequest camera_of(const Bounds& bounds, const ViewRequest& view);

class ViewTab {
public:
    ViewTab(std::shared_ptr<SharedScene> shared, Send send);
    ~ViewTab();  // stops and joins the render thread
    ViewTab(const ViewTab&) = delete;
    ViewTab& operator=(const ViewTab&) = delete;

    /// Sends the hello (scene, fields, histogram, first settings). Call once, first.
    void start();
    /// One text message from the page. Never blocks on rendering.
    void on_message(std::string_view text);
    void stop();

private:
    struct Command {
        std::string type;
        nlohmann::json body;
    };
    struct Settings {
        std::string field;
        bool xray = false;
        std::optional<std::array<double, 2>> xray_range;
        OverlapRule overlap = OverlapRule::average;
        std::vector<std::string> walls;
        std::vector<std::uint8_t> hidden;  ///< per grid
        std::string tf_json;
        double opacity_unit = 1.0;
        pipeline::LevelRequest level;
        double budget_seconds = 0.05;
        bool budget = true;
        glm::dvec3 background{0.0};
    };

    void error_reply(const std::string& message, const std::string& request, std::optional<std::int64_t> id);
    void send_json(const nlohmann::json& j);
    void run();
    void run_command(const Command& c);
    void apply_settings(const nlohmann::json& body);
    void rebuild_session();
    void rebuild_ladder();
    void show(std::size_t level);
    void render_view(const ViewRequest& view, bool still, const char* purpose);
    void measure_error(const nlohmann::json& body);
    nlohmann::json state_json() const;
    nlohmann::json histogram_json() const;
    nlohmann::json render_args(const ViewRequest& view, std::size_t level, int width, int height) const;

    std::shared_ptr<SharedScene> shared_;
    Send send_;

    // Network side (under mutex_).
    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<Command> commands_;
    std::optional<ViewRequest> pending_view_;
    std::int64_t last_view_id_ = std::numeric_limits<std::int64_t>::min();
    bool stopping_ = false;

    // Render thread side.
    Settings settings_;
    std::int64_t settings_version_ = 0;  ///< counts settings applied; frames and states carry it
    std::unique_ptr<pipeline::Session> session_;
    std::optional<TransferFunction> tf_;
    pipeline::BudgetLadder ladder_;
    std::unique_ptr<pipeline::BudgetController> budget_;
    std::vector<std::vector<std::uint8_t>> hidden_masks_;
    std::optional<ViewRequest> last_view_;
    bool last_was_moving_ = false;
    std::thread thread_;
};

}  // namespace polyvol::viewer
