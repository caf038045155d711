#pragma once
// A scripted HTTP server on a loopback port, for client tests without a daemon: the n-th
// connection is answered by the n-th handler, which writes raw bytes (so a test can cut a
// body short or drop a stream), then the connection closes.
#include <boost/asio.hpp>

#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace liqsph::testing {

class StubServer {
 public:
  using tcp = boost::asio::ip::tcp;
  // Gets the request (head and body) and writes the answer into the socket.
  using Handler = std::function<void(const std::string& request, tcp::socket& socket)>;

  explicit StubServer(std::vector<Handler> script)
      : acceptor_(io_, tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0)), script_(std::move(script)) {
    thread_ = std::thread([this] { serve(); });
  }
  ~StubServer() {
    boost::system::error_code ec;
    acceptor_.close(ec);
    if (thread_.joinable()) thread_.join();
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(acceptor_.local_endpoint().port()); }
  std::vector<std::string> requests() const {
    std::lock_guard lock(m_);
    return requests_;
  }

  static void write(tcp::socket& s, const std::string& bytes) {
    boost::system::error_code ec;
    boost::asio::write(s, boost::asio::buffer(bytes), ec);
  }

 private:
  void serve() {
    for (auto& handler : script_) {
      boost::system::error_code ec;
      tcp::socket socket(io_);
      acceptor_.accept(socket, ec);
      if (ec) return;
      std::string request;
      char buf[4096];
      std::size_t head_end = std::string::npos, want = 0;
      while (head_end == std::string::npos || request.size() < head_end + 4 + want) {
        const std::size_t n = socket.read_some(boost::asio::buffer(buf), ec);
        if (ec) break;
        request.append(buf, n);
        if (head_end == std::string::npos && (head_end = request.find("\r\n\r\n")) != std::string::npos) {
          const auto cl = request.find("Content-Length: ");
          if (cl != std::string::npos && cl < head_end) want = std::stoul(request.substr(cl + 16));
        }
      }
      {
        std::lock_guard lock(m_);
        requests_.push_back(request);
      }
      handler(request, socket);
      socket.shutdown(tcp::socket::shutdown_both, ec);
      socket.close(ec);
    }
  }

  boost::asio::io_context io_;
  tcp::acceptor acceptor_;
  std::vector<Handler> script_;
  mutable std::mutex m_;
  std::vector<std::string> requests_;
  std::thread thread_;
};

}  // namespace liqsph::testing
