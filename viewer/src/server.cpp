// SPDX-License-Identifier: MIT
// The network side: one io_context thread, HTTP for the page and a WebSocket per tab
// (Boost.Beast), the token on every request, and the tabs' lifetimes.
#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <deque>
#include <list>
#include <random>

#include "polyvol/mesh/error.hpp"
#include "polyvol/viewer.hpp"
#include "view_tab.hpp"
#include "web_assets.hpp"

namespace polyvol::viewer {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

std::string random_token() {
    std::random_device rd;
    static const char hex[] = "0123456789abcdef";
    std::string t;
    for (int i = 0; i < 32; ++i) t += hex[rd() % 16];
    return t;
}

/// Compares in time that does not depend on where the strings differ.
bool same_token(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    unsigned char d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
    return d == 0;
}

/// The value of `key` in a query string or a cookie header ("; "- or "&"-separated pairs).
std::string_view find_pair(std::string_view s, std::string_view key, char sep) {
    while (!s.empty()) {
        const std::size_t end = s.find(sep);
        std::string_view pair = s.substr(0, end);
        while (!pair.empty() && pair.front() == ' ') pair.remove_prefix(1);
        if (pair.size() > key.size() && pair.substr(0, key.size()) == key && pair[key.size()] == '=')
            return pair.substr(key.size() + 1);
        if (end == std::string_view::npos) break;
        s.remove_prefix(end + 1);
    }
    return {};
}

std::vector<std::string> common_fields(const Scene& scene) {
    std::vector<std::string> out;
    if (scene.grids().empty()) return out;
    const auto scalar_names = [](const Grid& g) {
        std::vector<std::string> n;
        // Scalar and vector fields (a vector field is shown by its magnitude, as every command
        // uses it); integer arrays (iblank, tags) are not fields to render.
        const auto renderable = [](const PropertyArray& arr) {
            return !std::holds_alternative<std::vector<std::int32_t>>(arr) && !std::holds_alternative<TupleArray>(arr);
        };
        for (const auto& [name, arr] : g.vertex_properties.all())
            if (renderable(arr)) n.push_back(name);
        for (const auto& [name, arr] : g.cell_properties.all())
            if (renderable(arr)) n.push_back(name);
        std::sort(n.begin(), n.end());
        n.erase(std::unique(n.begin(), n.end()), n.end());
        return n;
    };
    out = scalar_names(scene.grids().front());
    for (const Grid& g : scene.grids()) {
        const auto n = scalar_names(g);
        std::vector<std::string> both;
        std::set_intersection(out.begin(), out.end(), n.begin(), n.end(), std::back_inserter(both));
        out = std::move(both);
    }
    return out;
}

}  // namespace

struct Server::Impl {
    net::io_context ioc{1};
    tcp::acceptor acceptor{ioc};
    std::shared_ptr<SharedScene> shared;
    std::string token;
    std::string bind;
    std::atomic<std::size_t> open_tabs{0};

    // Tabs that closed: their render threads are joined here, off the network thread.
    std::mutex retire_mutex;
    std::condition_variable retire_wake;
    std::deque<std::shared_ptr<ViewTab>> retired;
    bool retire_stop = false;
    std::thread reaper;

    std::mutex sessions_mutex;
    std::vector<std::function<void()>> closers;   // close each open WebSocket
    std::vector<std::weak_ptr<ViewTab>> live_tabs;  // stopped when the loop ends

    void accept();
    void retire(std::shared_ptr<ViewTab> tab) {
        {
            std::lock_guard lk(retire_mutex);
            retired.push_back(std::move(tab));
        }
        retire_wake.notify_all();
    }
    void reap() {
        std::unique_lock lk(retire_mutex);
        while (true) {
            retire_wake.wait(lk, [&] { return retire_stop || !retired.empty(); });
            while (!retired.empty()) {
                std::shared_ptr<ViewTab> t = std::move(retired.front());
                retired.pop_front();
                lk.unlock();
                t->stop();
                t.reset();  // the tab's settings, levels and renderer go here
                open_tabs.fetch_sub(1);
                lk.lock();
            }
            if (retire_stop) return;
        }
    }
    bool authorised(const http::request<http::string_body>& req) const {
        const std::string_view target = req.target();
        const std::size_t q = target.find('?');
        if (q != std::string_view::npos && same_token(find_pair(target.substr(q + 1), "token", '&'), token)) return true;
        const auto cookie = req.find(http::field::cookie);
        return cookie != req.end() && same_token(find_pair(cookie->value(), "polyvol_token", ';'), token);
    }
};

namespace {

class WsSession : public std::enable_shared_from_this<WsSession> {
public:
    WsSession(tcp::socket&& socket, Server::Impl& server) : ws_(std::move(socket)), server_(server) {}

    void run(http::request<http::string_body> req) {
        ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
        // Messages up to 4x the cap are read and answered with an error; beyond, the
        // connection closes with "message too big".
        ws_.read_message_max(4 * server_.shared->options.max_message_bytes);
        ws_.async_accept(req, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
    }

private:
    void on_accept(beast::error_code ec) {
        if (ec) {
            server_.open_tabs.fetch_sub(1);
            return;
        }
        std::weak_ptr<WsSession> weak = shared_from_this();
        auto executor = ws_.get_executor();
        tab_ = std::make_shared<ViewTab>(server_.shared, [weak, executor](Outgoing m) {
            net::post(executor, [weak, m = std::move(m)]() mutable {
                if (auto s = weak.lock()) s->queue(std::move(m));
            });
        });
        {
            std::lock_guard lk(server_.sessions_mutex);
            server_.live_tabs.push_back(tab_);
            server_.closers.push_back([weak, executor] {
                net::post(executor, [weak] {
                    if (auto s = weak.lock()) s->close();
                });
            });
        }
        tab_->start();
        read();
    }

    void read() { ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this())); }

    void on_read(beast::error_code ec, std::size_t) {
        if (ec) {
            finish();
            return;
        }
        if (!ws_.got_text()) {
            queue({R"({"type":"error","message":"binary messages are not accepted: send JSON text","request":""})", false, false});
        } else {
            const auto data = buffer_.cdata();
            tab_->on_message(std::string_view(static_cast<const char*>(data.data()), data.size()));
        }
        buffer_.consume(buffer_.size());
        read();
    }

    void queue(Outgoing m) {
        if (closed_) return;
        // A client that falls behind loses frames, oldest first (never the one being written).
        if (m.frame) {
            std::size_t frames = 0;
            for (const Outgoing& q : queue_) frames += q.frame;
            if (frames >= 3)
                for (auto it = queue_.begin() + (writing_ ? 1 : 0); it != queue_.end(); ++it)
                    if (it->frame) {
                        queue_.erase(it);
                        break;
                    }
        }
        queue_.push_back(std::move(m));
        if (!writing_) write_next();
    }

    void write_next() {
        writing_ = true;
        ws_.binary(queue_.front().binary);
        ws_.async_write(net::buffer(queue_.front().data),
                        beast::bind_front_handler(&WsSession::on_write, shared_from_this()));
    }

    void on_write(beast::error_code ec, std::size_t) {
        writing_ = false;
        if (ec) {
            finish();
            return;
        }
        queue_.pop_front();
        if (!queue_.empty()) write_next();
    }

    void close() {
        if (closed_) return;
        ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) {});
    }

    void finish() {
        if (closed_) return;
        closed_ = true;
        queue_.clear();
        if (tab_) server_.retire(std::move(tab_));
    }

    websocket::stream<beast::tcp_stream> ws_;
    beast::flat_buffer buffer_;
    Server::Impl& server_;
    std::shared_ptr<ViewTab> tab_;
    std::deque<Outgoing> queue_;
    bool writing_ = false;
    bool closed_ = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    HttpSession(tcp::socket&& socket, Server::Impl& server) : stream_(std::move(socket)), server_(server) {}

    void run() {
        net::dispatch(stream_.get_executor(), beast::bind_front_handler(&HttpSession::read, shared_from_this()));
    }

private:
    void read() {
        parser_.emplace();
        parser_->header_limit(16 * 1024);
        parser_->body_limit(16 * 1024);
        stream_.expires_after(std::chrono::seconds(30));
        http::async_read(stream_, buffer_, *parser_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
    }

    void on_read(beast::error_code ec, std::size_t) {
        if (ec == http::error::end_of_stream || ec == beast::error::timeout) {
            close();
            return;
        }
        if (ec) {
            // Oversized or malformed: say so, then close.
            respond(http::status::bad_request, "bad request: " + ec.message() + "\n", "text/plain", false);
            return;
        }
        http::request<http::string_body> req = parser_->release();
        if (!server_.authorised(req)) {
            respond(http::status::forbidden, "403: this page needs its access token (the URL polyvol serve printed)\n",
                    "text/plain", req.keep_alive());
            return;
        }
        std::string_view target = req.target();
        const std::string_view path = target.substr(0, target.find('?'));
        if (websocket::is_upgrade(req)) {
            if (path != "/ws") {
                respond(http::status::not_found, "404\n", "text/plain", false);
                return;
            }
            if (server_.open_tabs.fetch_add(1) >= static_cast<std::size_t>(server_.shared->options.max_clients)) {
                server_.open_tabs.fetch_sub(1);
                respond(http::status::service_unavailable, "503: too many tabs open\n", "text/plain", false);
                return;
            }
            stream_.expires_never();
            std::make_shared<WsSession>(stream_.release_socket(), server_)->run(std::move(req));
            return;
        }
        if (req.method() != http::verb::get && req.method() != http::verb::head) {
            respond(http::status::method_not_allowed, "405\n", "text/plain", req.keep_alive());
            return;
        }
        const WebAsset* asset = find_web_asset(path == "/" ? "/index.html" : path);
        if (!asset) {
            respond(http::status::not_found, "404\n", "text/plain", req.keep_alive());
            return;
        }
        respond(http::status::ok, std::string(asset->data, asset->size), asset->content_type, req.keep_alive(),
                req.method() == http::verb::head);
    }

    void respond(http::status status, std::string body, std::string_view type, bool keep_alive, bool head = false) {
        auto res = std::make_shared<http::response<http::string_body>>(status, 11);
        res->set(http::field::server, "polyvol");
        res->set(http::field::content_type, type);
        res->set(http::field::cache_control, "no-store");
        res->set("X-Content-Type-Options", "nosniff");
        res->set("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' blob: data:; connect-src 'self'; style-src 'self'; script-src 'self'");
        // The page's later requests (script, style, WebSocket) carry the token as a cookie.
        if (status == http::status::ok)
            res->set(http::field::set_cookie, "polyvol_token=" + server_.token + "; Path=/; HttpOnly; SameSite=Strict");
        res->keep_alive(keep_alive);
        res->body() = std::move(body);
        res->prepare_payload();
        if (head) res->body().clear();
        http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
            if (ec || !res->keep_alive()) {
                self->close();
                return;
            }
            self->read();
        });
    }

    void close() {
        beast::error_code ec;
        stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    }

    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    std::optional<http::request_parser<http::string_body>> parser_;
    Server::Impl& server_;
};

}  // namespace

void Server::Impl::accept() {
    acceptor.async_accept(net::make_strand(ioc), [this](beast::error_code ec, tcp::socket socket) {
        if (ec) return;  // closed by stop()
        std::make_shared<HttpSession>(std::move(socket), *this)->run();
        accept();
    });
}

void check(const ServeOptions& o) {
    if (!(o.budget_seconds > 0.0) || !std::isfinite(o.budget_seconds)) throw Error("--budget must be a positive time");
    if (!(o.still_after_seconds >= 0.0)) throw Error("--still-after must be 0 or more");
    if (o.max_clients < 1) throw Error("--max-clients must be at least 1");
    if (o.max_message_bytes < 1024) throw Error("the message cap must be at least 1024 bytes");
    if (o.max_image_side < 16) throw Error("the image side cap must be at least 16");
    if (!o.token.empty() && o.token.size() < 8) throw Error("--token must have at least 8 characters");
    for (char c : o.token)
        if (!std::isalnum(static_cast<unsigned char>(c))) throw Error("--token must be letters and digits");
}

Server::Server(std::shared_ptr<Scene> scene, ServeOptions options) : impl_(std::make_unique<Impl>()) {
    check(options);
    impl_->shared = std::make_shared<SharedScene>();
    impl_->shared->scene = std::move(scene);
    impl_->shared->fields = common_fields(*impl_->shared->scene);
    impl_->token = options.token.empty() ? random_token() : options.token;
    impl_->bind = options.bind;
    impl_->shared->options = std::move(options);
    const ServeOptions& o = impl_->shared->options;
    // A first tab's settings, checked now so that a bad --tf or --field fails at start.
    {
        ViewTab probe(impl_->shared, [](Outgoing) {});
    }
    beast::error_code ec;
    const auto address = net::ip::make_address(o.bind, ec);
    if (ec) throw Error("--bind " + o.bind + ": not an IP address");
    const tcp::endpoint endpoint(address, o.port);
    impl_->acceptor.open(endpoint.protocol(), ec);
    if (!ec) impl_->acceptor.set_option(net::socket_base::reuse_address(true), ec);
    if (!ec) impl_->acceptor.bind(endpoint, ec);
    if (!ec) impl_->acceptor.listen(net::socket_base::max_listen_connections, ec);
    if (ec) throw Error("cannot listen on " + o.bind + ":" + std::to_string(o.port) + ": " + ec.message());
    impl_->reaper = std::thread([this] { impl_->reap(); });
}

Server::~Server() {
    stop();
    {
        std::lock_guard lk(impl_->retire_mutex);
        impl_->retire_stop = true;
    }
    impl_->retire_wake.notify_all();
    if (impl_->reaper.joinable()) impl_->reaper.join();
}

unsigned short Server::port() const { return impl_->acceptor.local_endpoint().port(); }
const std::string& Server::token() const { return impl_->token; }
std::size_t Server::tabs() const { return impl_->open_tabs.load(); }

std::string Server::url() const {
    const std::string host = impl_->bind.find(':') != std::string::npos ? "[" + impl_->bind + "]" : impl_->bind;
    return "http://" + host + ":" + std::to_string(port()) + "/?token=" + impl_->token;
}

void Server::run(bool handle_signals) {
    std::optional<net::signal_set> signals;
    if (handle_signals) {
        signals.emplace(impl_->ioc, SIGINT, SIGTERM);
        signals->async_wait([this](beast::error_code ec, int) {
            if (!ec) stop();
        });
    }
    impl_->accept();
    impl_->ioc.run();
    // The render threads of tabs still open end here, before the loop they post to goes.
    std::vector<std::weak_ptr<ViewTab>> tabs;
    {
        std::lock_guard lk(impl_->sessions_mutex);
        tabs.swap(impl_->live_tabs);
    }
    for (auto& w : tabs)
        if (auto t = w.lock()) t->stop();
}

void Server::stop() {
    net::post(impl_->ioc, [this] {
        beast::error_code ec;
        impl_->acceptor.close(ec);
        std::vector<std::function<void()>> closers;
        {
            std::lock_guard lk(impl_->sessions_mutex);
            closers.swap(impl_->closers);
        }
        for (auto& c : closers) c();
        // The WebSockets get a moment for their closing handshake; idle HTTP connections
        // are simply dropped with the loop.
        auto timer = std::make_shared<net::steady_timer>(impl_->ioc, std::chrono::milliseconds(200));
        timer->async_wait([this, timer](beast::error_code) { impl_->ioc.stop(); });
    });
}

}  // namespace polyvol::viewer
