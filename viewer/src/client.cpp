// SPDX-License-Identifier: MIT
#include "polyvol/viewer/client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <thread>

#include "polyvol/mesh/error.hpp"

namespace polyvol::viewer {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

struct Client::Impl {
    net::io_context ioc;
    websocket::stream<beast::tcp_stream> ws{ioc};
    beast::flat_buffer buffer;
    // One read stays outstanding across receive() calls that time out: cancelling it would
    // leave the WebSocket unusable.
    bool reading = false;
    bool read_done = false;
    beast::error_code read_error;
};

Client::Client(const std::string& host, unsigned short port, const std::string& token) : impl_(std::make_unique<Impl>()) {
    tcp::resolver resolver(impl_->ioc);
    beast::get_lowest_layer(impl_->ws).connect(resolver.resolve(host, std::to_string(port)));
    websocket::response_type res;
    beast::error_code ec;
    impl_->ws.handshake(res, host + ":" + std::to_string(port), "/ws?token=" + token, ec);
    if (ec) throw Error("WebSocket upgrade refused: HTTP " + std::to_string(res.result_int()));
    impl_->ws.read_message_max(std::size_t{256} << 20);
}

Client::~Client() = default;

void Client::send_text(const std::string& text) {
    impl_->ws.text(true);
    impl_->ws.write(net::buffer(text));
}

void Client::send_binary(const std::string& data) {
    impl_->ws.binary(true);
    impl_->ws.write(net::buffer(data));
}

std::optional<Received> Client::receive(std::chrono::milliseconds timeout) {
    Impl& m = *impl_;
    if (!m.reading) {
        m.buffer.consume(m.buffer.size());
        m.reading = true;
        m.read_done = false;
        m.ws.async_read(m.buffer, [&m](beast::error_code ec, std::size_t) {
            m.read_error = ec;
            m.read_done = true;
        });
    }
    m.ioc.restart();
    m.ioc.run_for(timeout);
    if (!m.read_done) return std::nullopt;  // still reading; the next call goes on
    m.reading = false;
    if (m.read_error) return std::nullopt;
    Received r;
    r.binary = m.ws.got_binary();
    const auto data = m.buffer.cdata();
    const std::string bytes(static_cast<const char*>(data.data()), data.size());
    if (!r.binary) {
        r.text = bytes;
        r.header = nlohmann::json::parse(bytes, nullptr, false);
        return r;
    }
    if (bytes.size() < 4) throw Error("a frame shorter than its header length");
    std::uint32_t n = 0;
    for (int i = 0; i < 4; ++i) n |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[static_cast<std::size_t>(i)])) << (8 * i);
    if (4 + static_cast<std::size_t>(n) > bytes.size()) throw Error("a frame's header runs past its end");
    r.header = nlohmann::json::parse(bytes.substr(4, n));
    r.image = bytes.substr(4 + n);
    return r;
}

std::optional<Received> Client::receive_type(const std::string& type, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (true) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
        if (left.count() <= 0) return std::nullopt;
        auto m = receive(left);
        if (!m) return std::nullopt;
        if (m->header.is_object() && m->header.value("type", "") == type) return m;
    }
}

void Client::close() {
    beast::error_code ec;
    impl_->ws.close(websocket::close_code::normal, ec);
}

std::pair<int, std::string> http_get(const std::string& host, unsigned short port, const std::string& target,
                                     const std::string& cookie) {
    net::io_context ioc;
    tcp::resolver resolver(ioc);
    beast::tcp_stream stream(ioc);
    stream.connect(resolver.resolve(host, std::to_string(port)));
    http::request<http::empty_body> req(http::verb::get, target, 11);
    req.set(http::field::host, host);
    if (!cookie.empty()) req.set(http::field::cookie, cookie);
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(stream, buffer, res);
    beast::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
    return {res.result_int(), res.body()};
}

}  // namespace polyvol::viewer
