// SPDX-License-Identifier: MIT
#pragma once
/// A blocking WebSocket client of `polyvol serve`, for tests, benchmarks and scripts written
/// in C++: connect with the token, send JSON text, receive text messages and frames.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace polyvol::viewer {

struct Received {
    bool binary = false;
    std::string text;         ///< a text message
    nlohmann::json header;    ///< a frame's header (binary), or the parsed text
    std::string image;        ///< a frame's PNG or JPEG file
};

class Client {
public:
    /// Opens ws://host:port/ws?token=TOKEN. Throws polyvol::Error with the HTTP status when
    /// the upgrade is refused (403 without the right token).
    Client(const std::string& host, unsigned short port, const std::string& token);
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    void send_text(const std::string& text);
    void send_json(const nlohmann::json& j) { send_text(j.dump()); }
    void send_binary(const std::string& data);
    /// The next message; std::nullopt after `timeout` or when the server closed.
    std::optional<Received> receive(std::chrono::milliseconds timeout = std::chrono::seconds(30));
    /// Messages until one whose JSON "type" (text) or header type (frame) is `type`.
    std::optional<Received> receive_type(const std::string& type, std::chrono::milliseconds timeout = std::chrono::seconds(30));
    void close();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// One plain HTTP GET of `target` ("/?token=..."): the status code and body.
std::pair<int, std::string> http_get(const std::string& host, unsigned short port, const std::string& target,
                                     const std::string& cookie = {});

}  // namespace polyvol::viewer
