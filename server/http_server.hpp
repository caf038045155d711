#pragma once
// HttpServer: the listening socket and one asynchronous Session per connection (HTTP/1.1
// with keep-alive). Each request must arrive whole within request_timeout (slowloris),
// with headers under max_header_bytes (431) and a body under max_body_bytes (413); a
// request Beast cannot parse gets a 400 and the connection is closed, as does one whose
// Reply says `close` (framing in doubt, see request_checks.hpp); such a close drains the
// client's remaining bytes briefly first. Event-stream requests hand their socket over to
// a StreamSession. String replies being written count against max-reply-bytes-in-flight,
// all connections together: past it a reply over 1 MiB gets 503 busy (stalled readers).
#include <boost/asio/ip/tcp.hpp>

#include "server/service.hpp"

namespace liqsphd {

class HttpServer {
 public:
  HttpServer(boost::asio::io_context& ioc, Service& svc);
  // Binds and starts accepting; returns the bound port (useful with port 0).
  unsigned short listen(const std::string& address, unsigned short port);
  void stop_accepting();

 private:
  void accept();
  boost::asio::io_context& ioc_;
  Service& svc_;
  boost::asio::ip::tcp::acceptor acceptor_;
};

}  // namespace liqsphd
