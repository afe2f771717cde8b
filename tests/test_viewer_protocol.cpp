// SPDX-License-Identifier: MIT
// polyvol serve's protocol, through a real WebSocket client: the token, frames of the right
// size and the same bits as the pipeline's render, errors for malformed, oversized and
// out-of-order messages (the tab goes on), the newest view winning, tabs of their own.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "polyvol/pipeline.hpp"
#include "polyvol/viewer.hpp"
#include "polyvol/viewer/client.hpp"

namespace polyvol::viewer {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

const std::string token = "protocoltest42";

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::shared_ptr<Scene> bluntfin() {
    static std::shared_ptr<Scene> scene = [] {
        pipeline::SceneRequest r;
        r.specs = {std::string(POLYVOL_DATA_DIR) + "/bluntfinxyz.bin+" + POLYVOL_DATA_DIR + "/bluntfinq.bin"};
        return std::make_shared<Scene>(pipeline::load_grids(r));
    }();
    return scene;
}

std::string tf_path() { return std::string(POLYVOL_DATA_DIR) + "/bluntfin_density_tf.json"; }

class ViewerProtocol : public ::testing::Test {
protected:
    void SetUp() override { start({}); }
    void TearDown() override { finish(); }

    void start(std::function<void(ServeOptions&)> adjust) {
        finish();
        ServeOptions o;
        o.port = 0;
        o.token = token;
        o.budget_seconds = 0.02;
        o.still_after_seconds = 0.0;
        o.max_clients = 3;
        o.max_message_bytes = 4096;
        o.tf_json = read_text(tf_path());
        if (adjust) adjust(o);
        server_ = std::make_unique<Server>(bluntfin(), o);
        thread_ = std::thread([this] { server_->run(); });
    }
    void finish() {
        if (!server_) return;
        server_->stop();
        thread_.join();
        server_.reset();
    }
    std::unique_ptr<Client> connect() {
        auto c = std::make_unique<Client>("127.0.0.1", server_->port(), token);
        const auto hello = c->receive_type("hello");
        EXPECT_TRUE(hello) << "no hello";
        return c;
    }
    static json view(std::int64_t id, int w, int h, bool moving = false) {
        return {{"type", "view"}, {"id", id}, {"azimuth", 30}, {"elevation", 20}, {"zoom", 1.0},
                {"width", w},     {"height", h}, {"moving", moving}};
    }
    static Received frame(Client& c) {
        auto f = c.receive_type("frame");
        EXPECT_TRUE(f) << "no frame";
        return f ? *f : Received{};
    }
    static std::string error_of(Client& c) {
        auto e = c.receive_type("error", 10s);
        return e ? e->header.value("message", "") : "<no error reply>";
    }

    std::unique_ptr<Server> server_;
    std::thread thread_;
};

/// The width and height of a PNG file, from its IHDR chunk.
std::pair<int, int> png_size(const std::string& png) {
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    const auto be = [&](std::size_t at) {
        return (static_cast<unsigned char>(png[at]) << 24) | (static_cast<unsigned char>(png[at + 1]) << 16) |
               (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
    };
    return {be(16), be(20)};
}

TEST_F(ViewerProtocol, EveryHttpRequestNeedsTheToken) {
    const auto port = server_->port();
    EXPECT_EQ(http_get("127.0.0.1", port, "/").first, 403);
    EXPECT_EQ(http_get("127.0.0.1", port, "/?token=protocoltest43").first, 403);
    EXPECT_EQ(http_get("127.0.0.1", port, "/viewer.js").first, 403);
    const auto [status, body] = http_get("127.0.0.1", port, "/?token=" + token);
    EXPECT_EQ(status, 200);
    EXPECT_NE(body.find("<canvas id=\"view\""), std::string::npos);
    // The page's own later requests carry the cookie the first response set.
    EXPECT_EQ(http_get("127.0.0.1", port, "/viewer.js", "polyvol_token=" + token).first, 200);
    EXPECT_EQ(http_get("127.0.0.1", port, "/viewer.css", "polyvol_token=wrongwrong").first, 403);
    // Nothing names a file: paths outside the page's three are not found.
    EXPECT_EQ(http_get("127.0.0.1", port, "/../../etc/passwd?token=" + token).first, 404);
    EXPECT_EQ(http_get("127.0.0.1", port, "/examples/data/bluntfinq.bin?token=" + token).first, 404);
}

TEST_F(ViewerProtocol, TheWebSocketUpgradeNeedsTheToken) {
    try {
        Client c("127.0.0.1", server_->port(), "notthetoken");
        FAIL() << "upgrade accepted without the token";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("HTTP 403"), std::string::npos) << e.what();
    }
}

TEST_F(ViewerProtocol, HelloDescribesTheScene) {
    Client c("127.0.0.1", server_->port(), token);
    const auto hello = c.receive_type("hello");
    ASSERT_TRUE(hello);
    const json& h = hello->header;
    ASSERT_EQ(h["grids"].size(), 1u);
    EXPECT_EQ(h["grids"][0]["faces"], 115816);
    EXPECT_EQ(h["grids"][0]["kind"], "curvilinear");
    EXPECT_EQ(h["presets"].size(), 16u);
    EXPECT_NE(std::find(h["fields"].begin(), h["fields"].end(), "density"), h["fields"].end());
    EXPECT_EQ(h["state"]["field"], "density");
    EXPECT_EQ(h["state"]["histogram"]["counts"].size(), 256u);
    EXPECT_EQ(h["state"]["tf"]["opacity"].size(), 8u);  // the bundled transfer function's
}

TEST_F(ViewerProtocol, AStillViewGivesAPngFrameOfItsSizeWithThePipelinesBits) {
    auto c = connect();
    c->send_json(view(1, 320, 200));
    const Received f = frame(*c);
    EXPECT_EQ(f.header["id"], 1);
    EXPECT_EQ(f.header["format"], "png");
    EXPECT_EQ(f.header["still"], true);
    EXPECT_EQ(f.header["width"], 320);
    EXPECT_EQ(f.header["height"], 200);
    EXPECT_EQ(png_size(f.image), (std::pair<int, int>{320, 200}));

    // The same frame from the pipeline, with the camera the server reports.
    pipeline::Session s(bluntfin(), pipeline::SessionSetup("density"));
    const TransferFunction tf = read_transfer_function(tf_path());
    pipeline::RenderRequest r;
    r.tf = &tf;
    const json& cam = f.header["camera"];
    r.camera.eye = glm::dvec3(cam["eye"][0], cam["eye"][1], cam["eye"][2]);
    r.camera.centre = glm::dvec3(cam["centre"][0], cam["centre"][1], cam["centre"][2]);
    r.camera.up = glm::dvec3(cam["up"][0], cam["up"][1], cam["up"][2]);
    r.camera.zoom = cam["zoom"];
    r.width = 320;
    r.height = 200;
    std::vector<std::uint8_t> rgb;
    s.render(r, [&](int, const Image& im) { rgb = to_rgb8(im); });
    const std::vector<std::uint8_t> png = encode_png(320, 200, 3, rgb);
    EXPECT_TRUE(std::string(png.begin(), png.end()) == f.image) << "the frame differs from the pipeline's render";
}

TEST_F(ViewerProtocol, AMovingViewGivesAJpegAtTheBudgetsChoice) {
    auto c = connect();
    c->send_json(view(1, 400, 400, false));  // a still frame first: the cost model's first sample
    frame(*c);
    c->send_json(view(2, 400, 400, true));
    const Received f = frame(*c);
    EXPECT_EQ(f.header["format"], "jpeg");
    EXPECT_EQ(f.header["still"], false);
    EXPECT_EQ(static_cast<unsigned char>(f.image[0]), 0xff);
    EXPECT_EQ(static_cast<unsigned char>(f.image[1]), 0xd8);
    const double scale = f.header["scale"];
    EXPECT_EQ(f.header["width"], static_cast<int>(std::lround(400 * scale)));
    EXPECT_LT(f.header["level"].get<int>(), f.header["levels"].get<int>());
    EXPECT_GT(f.header["levels"].get<int>(), 1);
    EXPECT_GT(f.header["predicted_ms"].get<double>(), 0.0);
}

TEST_F(ViewerProtocol, MalformedMessagesAreAnsweredAndTheTabGoesOn) {
    auto c = connect();
    c->send_text("this is not json");
    EXPECT_EQ(error_of(*c), "not JSON");
    c->send_text("[1, 2, 3]");
    EXPECT_EQ(error_of(*c), "a message is a JSON object with a string 'type'");
    c->send_json({{"type", "fly"}});
    EXPECT_EQ(error_of(*c), "unknown message type 'fly'");
    c->send_json({{"type", "view"}, {"id", "seven"}});
    EXPECT_EQ(error_of(*c), "'id' must be an integer");
    c->send_json({{"type", "view"}, {"id", 1}, {"elevation", 100}});
    EXPECT_EQ(error_of(*c), "'elevation' must be a finite number in [-90.000000, 90.000000]");
    c->send_json({{"type", "view"}, {"id", 2}, {"width", 100000}});
    EXPECT_NE(error_of(*c).find("'width' must be"), std::string::npos);
    c->send_binary("\x01\x02");
    EXPECT_EQ(error_of(*c), "binary messages are not accepted: send JSON text");
    c->send_json({{"type", "settings"}, {"decimation", {{"strategy", "features"}}}});
    EXPECT_EQ(error_of(*c), "strategy features needs --buckets N or --target FRACTION");
    c->send_json({{"type", "settings"}, {"tf", "{\"color\": []}"}});
    EXPECT_NE(error_of(*c).find("transfer function"), std::string::npos);
    c->send_json({{"type", "screenshot"}});
    EXPECT_EQ(error_of(*c), "no view yet: send a view first");
    // Still serving.
    c->send_json(view(3, 64, 48));
    EXPECT_EQ(frame(*c).header["width"], 64);
}

TEST_F(ViewerProtocol, OversizedMessagesGetAnErrorOrCloseTheSocket) {
    auto c = connect();
    c->send_text(std::string(5000, ' ') + "{}");
    EXPECT_EQ(error_of(*c), "message of 5002 bytes; the limit is 4096");
    c->send_json(view(1, 32, 32));
    EXPECT_EQ(frame(*c).header["width"], 32);
    // Beyond four times the cap the server does not read it: the socket closes.
    c->send_text(std::string(20000, ' '));
    EXPECT_FALSE(c->receive_type("frame", 10s));
}

TEST_F(ViewerProtocol, ViewsOutOfOrderAreRefused) {
    auto c = connect();
    c->send_json(view(5, 32, 32));
    EXPECT_EQ(frame(*c).header["id"], 5);
    c->send_json(view(3, 32, 32));
    EXPECT_EQ(error_of(*c), "out of order: view 3 after view 5");
    c->send_json(view(5, 32, 32));
    EXPECT_EQ(error_of(*c), "out of order: view 5 after view 5");
}

TEST_F(ViewerProtocol, StaleViewsAreDroppedAndTheNewestWins) {
    auto c = connect();
    for (int id = 1; id <= 40; ++id) c->send_json(view(id, 300, 300, true));
    std::set<std::int64_t> dropped, framed;
    while (true) {
        auto m = c->receive(30s);
        ASSERT_TRUE(m) << "the newest view's frame never came";
        const std::string type = m->header.value("type", "");
        if (type == "dropped") dropped.insert(m->header["id"].get<std::int64_t>());
        if (type == "frame") {
            framed.insert(m->header["id"].get<std::int64_t>());
            if (m->header["id"] == 40) break;
        }
    }
    EXPECT_FALSE(dropped.empty());
    EXPECT_EQ(dropped.size() + framed.size(), 40u) << "every view is either drawn or dropped";
    for (std::int64_t id : dropped) EXPECT_EQ(framed.count(id), 0u) << "view " << id << " both dropped and drawn";
}

TEST_F(ViewerProtocol, SettingsChangeTheLevelAndAreReportedInTheState) {
    auto c = connect();
    c->send_json(view(1, 100, 100));
    frame(*c);
    c->send_json({{"type", "settings"}, {"id", 2}, {"decimation", {{"strategy", "features"}, {"buckets", 4}}}});
    const auto state = c->receive_type("state");
    ASSERT_TRUE(state);
    pipeline::Session s(bluntfin(), pipeline::SessionSetup("density"));
    pipeline::LevelRequest features;
    features.strategy = "features";
    features.buckets = 4;
    const pipeline::Level expected = s.decimate(features);
    EXPECT_EQ(state->header["level"]["decimation"].get<double>(), expected.decimation());
    EXPECT_EQ(state->header["level"]["faces_kept"].get<std::size_t>(), expected.faces_kept());
    EXPECT_EQ(state->header["decimation"]["strategy"], "features");
    // The last view is redrawn at the new level.
    const Received f = frame(*c);
    EXPECT_EQ(f.header["decimation"].get<double>(), expected.decimation());
    EXPECT_EQ(f.header["settings"], state->header["version"]);
    // A refused change leaves the settings as they were.
    c->send_json({{"type", "settings"}, {"field", "nope"}, {"decimation", {{"strategy", ""}}}});
    EXPECT_NE(error_of(*c).find("no field 'nope'"), std::string::npos);
    c->send_json({{"type", "state"}});
    const auto again = c->receive_type("state");
    ASSERT_TRUE(again);
    EXPECT_EQ(again->header["field"], "density");
    EXPECT_EQ(again->header["decimation"]["strategy"], "features");
}

TEST_F(ViewerProtocol, AutoIsJudgedOnceAndShowsItsChoice) {
    auto c = connect();
    c->send_json(view(1, 100, 100));
    frame(*c);
    c->send_json({{"type", "settings"}, {"id", 2}, {"decimation", {{"strategy", "auto"}, {"target", 0.6}}}});
    const auto state = c->receive_type("state");
    ASSERT_TRUE(state);
    // The level drawn is the one `polyvol decimate --strategy auto --target 0.6` gives.
    pipeline::Session s(bluntfin(), pipeline::SessionSetup("density"));
    pipeline::LevelRequest a;
    a.strategy = "auto";
    a.target = 0.6;
    const pipeline::Level expected = s.decimate(a);
    EXPECT_EQ(state->header["level"]["decimation"].get<double>(), expected.decimation());
    EXPECT_EQ(state->header["level"]["faces_kept"].get<std::size_t>(), expected.faces_kept());
    EXPECT_EQ(state->header["decimation"]["strategy"], "auto");
    const Received f = frame(*c);
    EXPECT_EQ(f.header["decimation"].get<double>(), expected.decimation());
    // auto without a target is refused as the command line refuses it.
    c->send_json({{"type", "settings"}, {"decimation", {{"strategy", "auto"}}}});
    EXPECT_NE(error_of(*c).find("auto needs --target"), std::string::npos);
}

TEST_F(ViewerProtocol, EachTabHasItsOwnViewAndClosingFreesIt) {
    auto a = connect();
    auto b = connect();
    a->send_json({{"type", "settings"}, {"xray", true}});
    ASSERT_TRUE(a->receive_type("state"));
    a->send_json(view(1, 80, 60));
    b->send_json(view(1, 50, 40));
    const Received fa = frame(*a);
    const Received fb = frame(*b);
    EXPECT_EQ(fa.header["width"], 80);
    EXPECT_EQ(fb.header["width"], 50);
    EXPECT_NE(fa.header["render_args"][0], fb.header["render_args"][0]);  // --xray against --tf
    EXPECT_EQ(server_->tabs(), 2u);
    auto c = connect();
    EXPECT_EQ(server_->tabs(), 3u);
    try {
        Client d("127.0.0.1", server_->port(), token);  // max_clients 3
        FAIL() << "a fourth tab was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("HTTP 503"), std::string::npos) << e.what();
    }
    a->close();
    b->close();
    c->close();
    for (int i = 0; i < 100 && server_->tabs() > 0; ++i) std::this_thread::sleep_for(50ms);
    EXPECT_EQ(server_->tabs(), 0u);
}

TEST_F(ViewerProtocol, ScreenshotAndErrorMetricOnDemand) {
    auto c = connect();
    c->send_json(view(1, 64, 64));
    frame(*c);
    c->send_json({{"type", "screenshot"}, {"id", 2}, {"width", 128}, {"height", 96}});
    const Received shot = frame(*c);
    EXPECT_EQ(shot.header["purpose"], "screenshot");
    EXPECT_EQ(png_size(shot.image), (std::pair<int, int>{128, 96}));
    c->send_json({{"type", "error_metric"}, {"id", 3}, {"views", 2}, {"size", 32}});
    ASSERT_TRUE(c->receive_type("progress"));
    const auto full = c->receive_type("metric", 60s);
    ASSERT_TRUE(full);
    EXPECT_EQ(full->header["error"].get<double>(), 0.0);  // no decimation: the images are the reference
    c->send_json({{"type", "settings"}, {"decimation", {{"strategy", "uniform-range"}, {"buckets", 2}}}});
    ASSERT_TRUE(c->receive_type("state"));
    c->send_json({{"type", "error_metric"}, {"id", 4}, {"views", 2}, {"size", 32}});
    const auto decimated = c->receive_type("metric", 60s);
    ASSERT_TRUE(decimated);
    EXPECT_GT(decimated->header["error"].get<double>(), 0.0);
    EXPECT_EQ(decimated->header["per_view"].size(), 4u);  // 2 views x the below/above ramps
}

TEST_F(ViewerProtocol, StopEndsRunWithTabsOpen) {
    auto c = connect();
    c->send_json(view(1, 32, 32));
    frame(*c);
    finish();  // joins run(): must return with the tab still open
    EXPECT_FALSE(c->receive(2s));
}

TEST(ViewerOptions, ImpossibleOptionsAreRefused) {
    ServeOptions o;
    o.budget_seconds = 0.0;
    EXPECT_THROW(check(o), Error);
    o = {};
    o.token = "short";
    EXPECT_THROW(check(o), Error);
    o = {};
    o.token = "has spaces in it";
    EXPECT_THROW(check(o), Error);
    o = {};
    o.port = 0;
    o.field = "nope";
    try {
        Server s(bluntfin(), o);
        FAIL() << "a missing field was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("no field 'nope'"), std::string::npos) << e.what();
    }
    o = {};
    o.bind = "not-an-address";
    EXPECT_THROW(Server(bluntfin(), o), Error);
}

}  // namespace
}  // namespace polyvol::viewer
