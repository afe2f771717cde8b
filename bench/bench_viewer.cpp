// SPDX-License-Identifier: MIT
// The web viewer end to end: time from a camera message to its frame received, through a
// real WebSocket, with the server in this process on its own threads.
//
//   bench_viewer SPEC... [--tf F] [--size 800] [--budget-ms 50] [--drag-frames 120]
//                        [--still-frames 15] [--send-hz 60] [--no-budget] [--json]
//
// Three phases on one tab: still views with no budget (each a full-quality PNG: the time a
// user waits without a budget); a drag, camera messages sent at --send-hz turning the view
// half a degree each, the server choosing level and resolution within --budget-ms (JPEG);
// then the release, timed until the full-quality PNG arrives. Reports median and p95 of
// camera-to-frame latency, the share of drag frames within 1.5x the budget, the levels and
// scales chosen, and the frames dropped as stale.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "polyvol/pipeline.hpp"
#include "polyvol/viewer.hpp"
#include "polyvol/viewer/client.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;
using namespace polyvol;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const double x = p * static_cast<double>(v.size() - 1);
    const auto i = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

json summary(const std::vector<double>& v) {
    return {{"n", v.size()}, {"median_ms", percentile(v, 0.5)}, {"p95_ms", percentile(v, 0.95)},
            {"max_ms", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> specs;
    std::string tf;
    int size = 800, drag_frames = 120, still_frames = 15;
    double budget_ms = 50, send_hz = 60;
    bool as_json = false, budget = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const auto next = [&] {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return std::string(argv[++i]);
        };
        if (a == "--tf") tf = next();
        else if (a == "--size") size = std::stoi(next());
        else if (a == "--budget-ms") budget_ms = std::stod(next());
        else if (a == "--drag-frames") drag_frames = std::stoi(next());
        else if (a == "--still-frames") still_frames = std::stoi(next());
        else if (a == "--send-hz") send_hz = std::stod(next());
        else if (a == "--json") as_json = true;
        else if (a == "--no-budget") budget = false;
        else specs.push_back(a);
    }
    if (specs.empty()) {
        std::fprintf(stderr, "usage: bench_viewer SPEC... [--tf F] [--size 800] [--budget-ms 50] [--json]\n");
        return 2;
    }
    try {
        pipeline::SceneRequest req;
        req.specs = specs;
        auto scene = std::make_shared<Scene>(pipeline::load_grids(req));
        viewer::ServeOptions o;
        o.port = 0;
        o.budget_seconds = budget_ms * 1e-3;
        o.still_after_seconds = 0.0;  // the release says when to draw still
        if (!tf.empty()) {
            std::ifstream in(tf, std::ios::binary);
            std::ostringstream s;
            s << in.rdbuf();
            o.tf_json = s.str();
        }
        viewer::Server server(scene, o);
        std::thread serving([&] { server.run(); });
        struct Join {  // an error below still stops the server and joins its thread
            viewer::Server& s;
            std::thread& t;
            ~Join() {
                if (t.joinable()) {
                    s.stop();
                    t.join();
                }
            }
        } join{server, serving};
        viewer::Client client("127.0.0.1", server.port(), server.token());
        if (!client.receive_type("hello", std::chrono::minutes(10))) throw Error("no hello from the server");
        std::int64_t id = 0;
        double azimuth = 30.0;
        const auto view = [&](bool moving) {
            return json{{"type", "view"}, {"id", ++id}, {"azimuth", azimuth}, {"elevation", 20},
                        {"width", size},  {"height", size}, {"moving", moving}};
        };

        // 1. Still views, no budget: send, wait for the frame, turn a little, again.
        std::vector<double> still;
        for (int k = 0; k <= still_frames; ++k) {
            azimuth += 0.5;
            const auto t = Clock::now();
            client.send_json(view(false));
            if (!client.receive_type("frame", std::chrono::minutes(5))) throw Error("a still frame did not come");
            if (k > 0) still.push_back(ms_since(t));  // the first warms the buffers
        }

        // 2. A drag: camera messages at send_hz, frames read between sends; with --no-budget
        //    every moving frame is the user's level at full size (still JPEG).
        if (!budget) {
            client.send_json({{"type", "settings"}, {"budget", false}});
            if (!client.receive_type("state", std::chrono::minutes(5))) throw Error("no state after turning the budget off");
            if (!client.receive_type("frame", std::chrono::minutes(5))) throw Error("no redraw after turning the budget off");
        }
        std::map<std::int64_t, Clock::time_point> sent;
        std::vector<double> drag;
        std::map<std::string, int> chosen;
        std::size_t dropped = 0, within = 0;
        const auto period = std::chrono::duration<double>(1.0 / send_hz);
        const auto drag_start = Clock::now();
        std::int64_t last_drag_id = 0;
        std::map<std::string, std::vector<double>> parts;  // the server's own timings of drag frames
        const auto on_drag_frame = [&](const viewer::Received& m) {
            for (const char* k : {"queued_ms", "show_ms", "render_call_ms", "frame_ms", "encode_ms"})
                parts[k].push_back(m.header.value(k, 0.0));
            drag.push_back(ms_since(sent.at(m.header["id"].get<std::int64_t>())));
            within += m.header["frame_ms"].get<double>() <= 1.5 * budget_ms;
            char key[64];
            std::snprintf(key, sizeof key, "level %d, scale %.3g", m.header["level"].get<int>(),
                          m.header["scale"].get<double>());
            ++chosen[key];
        };
        for (int k = 0; k < drag_frames; ++k) {
            azimuth += 0.5;
            const json v = view(true);
            last_drag_id = v["id"];
            sent[last_drag_id] = Clock::now();
            client.send_json(v);
            const auto next_send = drag_start + std::chrono::duration_cast<Clock::duration>(period * (k + 1));
            while (Clock::now() < next_send) {
                auto m = client.receive(std::chrono::duration_cast<std::chrono::milliseconds>(next_send - Clock::now()) +
                                        std::chrono::milliseconds(1));
                if (!m) break;
                const std::string type = m->header.value("type", "");
                if (type == "dropped") ++dropped;
                if (type == "frame") on_drag_frame(*m);
            }
        }
        // Frames still on their way for the drag.
        while (true) {
            auto m = client.receive(std::chrono::milliseconds(2000));
            if (!m) break;
            const std::string type = m->header.value("type", "");
            if (type == "dropped") ++dropped;
            if (type != "frame") continue;
            on_drag_frame(*m);
            if (m->header["id"] == last_drag_id) break;
        }

        // 3. Release: the full-quality frame.
        const auto t_release = Clock::now();
        client.send_json(view(false));
        auto f = client.receive_type("frame", std::chrono::minutes(5));
        if (!f) throw Error("the still frame after release did not come");
        const double release_ms = ms_since(t_release);

        json out{{"specs", specs},
                 {"size", size},
                 {"budget_ms", budget_ms},
                 {"budget", budget},
                 {"send_hz", send_hz},
                 {"still_no_budget", summary(still)},
                 {"drag", summary(drag)},
                 {"drag_frames_sent", drag_frames},
                 {"drag_frames_received", drag.size()},
                 {"drag_dropped", dropped},
                 {"drag_render_within_1.5x_budget", drag.empty() ? 0.0 : static_cast<double>(within) / static_cast<double>(drag.size())},
                 {"drag_levels", chosen},
                 {"drag_server_median_ms", [&] {
                      json j;
                      for (const auto& [k, v] : parts) j[k] = percentile(v, 0.5);
                      return j;
                  }()},
                 {"release_to_full_quality_ms", release_ms},
                 {"full_quality_frame_ms", f->header["frame_ms"]}};
        client.close();
        server.stop();
        serving.join();
        if (as_json) {
            std::printf("%s\n", out.dump(2).c_str());
            return 0;
        }
        if (budget) std::printf("%dx%d, budget %.0f ms, camera messages at %.0f Hz\n", size, size, budget_ms, send_hz);
        else std::printf("%dx%d, no budget, camera messages at %.0f Hz\n", size, size, send_hz);
        std::printf("still, no budget: median %.1f ms, p95 %.1f ms (camera message to PNG frame received)\n",
                    out["still_no_budget"]["median_ms"].get<double>(), out["still_no_budget"]["p95_ms"].get<double>());
        std::printf("drag: %zu of %d frames drawn, %zu dropped as stale; latency median %.1f ms, p95 %.1f ms; "
                    "render within 1.5x budget %.0f%%\n",
                    drag.size(), drag_frames, dropped, out["drag"]["median_ms"].get<double>(),
                    out["drag"]["p95_ms"].get<double>(), 100.0 * out["drag_render_within_1.5x_budget"].get<double>());
        for (const auto& [k, n] : chosen) std::printf("  %s: %d frames\n", k.c_str(), n);
        std::printf("release to full quality: %.1f ms (its render %.1f ms)\n", release_ms, f->header["frame_ms"].get<double>());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_viewer: %s\n", e.what());
        return 2;
    }
    return 0;
}
