#include "server/http_server.hpp"

#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include <array>
#include <chrono>
#include <cstdio>

#include "server/problem.hpp"
#include "server/range_file_body.hpp"
#include "server/router.hpp"
#include "server/stream_session.hpp"
#include "server/study_stream_session.hpp"

namespace liqsphd {

namespace beast = boost::beast;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

std::chrono::milliseconds ms(double s) { return std::chrono::milliseconds(static_cast<long>(s * 1000)); }

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket&& socket, Service& svc) : stream_(std::move(socket)), svc_(svc) { ++svc_.metrics.open_connections; }
  ~Session() {
    release();
    --svc_.metrics.open_connections;
  }
  void start() {
    net::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); });
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(svc_.config.limits.max_header_bytes));
    parser_->body_limit(svc_.config.limits.max_body_bytes);
    stream_.expires_after(ms(svc_.config.limits.request_timeout_s));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == net::error::eof ||
        ec == net::error::connection_reset || ec == net::error::operation_aborted) {
      // A client that went quiet (or trickled bytes for too long) is simply let go.
      return close();
    }
    if (ec) {
      Reply r;
      if (ec == http::error::body_limit)
        r = problem(http::status::payload_too_large, "payload-too-large", "Request body too large",
                    "the limit is " + std::to_string(svc_.config.limits.max_body_bytes) + " bytes");
      else if (ec == http::error::header_limit)
        r = problem(http::status::request_header_fields_too_large, "headers-too-large", "Request headers too large",
                    "the limit is " + std::to_string(svc_.config.limits.max_header_bytes) + " bytes");
      else
        r = problem(http::status::bad_request, "bad-request", "Malformed HTTP request", ec.message());
      r.route = "malformed";
      svc_.metrics.observe_request(r.route, static_cast<int>(r.status), 0);
      return send(std::move(r), false, 11, false);
    }
    auto req = parser_->release();
    const auto t0 = std::chrono::steady_clock::now();
    Reply r = route(svc_, req);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (r.stream) {
      svc_.metrics.observe_request(r.route, 200, took);
      stream_.expires_never();
      if (!r.stream->study_id.empty())
        std::make_shared<StudyStreamSession>(std::move(stream_), svc_, *r.stream)->start();
      else
        std::make_shared<StreamSession>(std::move(stream_), svc_, *r.stream, std::move(buffer_))->start();
      return;
    }
    const bool head = req.method() == http::verb::head;
    if (!r.file && !head && !hold(r.body.size())) {
      const std::string route_name = r.route;
      const bool close_after = r.close;
      r = problem(http::status::service_unavailable, "busy", "Busy",
                  "replies of " + std::to_string(svc_.metrics.reply_bytes_in_flight.load()) +
                      " bytes are waiting for their readers, and this one of " + std::to_string(r.body.size()) +
                      " bytes would pass max-reply-bytes-in-flight (" +
                      std::to_string(svc_.config.limits.max_reply_bytes_in_flight) + "); try again later")
              .header("Retry-After", "5");
      r.route = route_name;
      r.close = close_after;
      ++svc_.metrics.replies_refused_busy;
    }
    svc_.metrics.observe_request(r.route, static_cast<int>(r.status), took);
    const bool keep_alive = req.keep_alive() && !r.close;
    send(std::move(r), keep_alive, req.version(), head);
  }

  // A string reply's body counts in Metrics::reply_bytes_in_flight from here until its
  // write ends (release(): written, failed, or the session died), so that clients which
  // ask and never read cannot pile up memory: a reply over 1 MiB that would pass
  // max-reply-bytes-in-flight is refused instead (unless none is in flight, so that any
  // reply max-reply-values allows can be had). Files stream from disk and do not count.
  bool hold(std::size_t n) {
    constexpr std::size_t kSmall = std::size_t{1} << 20;
    auto& total = svc_.metrics.reply_bytes_in_flight;
    const std::size_t before = total.fetch_add(n);
    if (n > kSmall && before > 0 && before + n > svc_.config.limits.max_reply_bytes_in_flight) {
      total.fetch_sub(n);
      return false;
    }
    held_ += n;
    return true;
  }
  void release() {
    svc_.metrics.reply_bytes_in_flight.fetch_sub(held_);
    held_ = 0;
  }

  template <class Body>
  void finish_headers(http::response<Body>& res, const Reply& r) {
    res.set(http::field::server, "liqsphd");
    if (!r.content_type.empty()) res.set(http::field::content_type, r.content_type);
    for (const auto& [k, v] : r.headers) res.set(k, v);
  }

  void send(Reply r, bool keep_alive, unsigned version, bool head) {
    const double write_timeout = r.file ? 600 : 30;
    stream_.expires_after(ms(write_timeout));
    if (r.file) {
      auto res = std::make_shared<http::response<RangeFileBody>>(r.status, version);
      finish_headers(*res, r);
      res->keep_alive(keep_alive);
      beast::error_code ec;
      res->body().file.open(r.file->path.c_str(), beast::file_mode::scan, ec);
      if (ec) {
        return send(problem(http::status::not_found, "not-found", "No such result file", "it went away"), keep_alive,
                    version, head);
      }
      res->body().offset = r.file->offset;
      res->body().length = head ? 0 : r.file->length;
      res->content_length(r.file->length);
      write(res);
      return;
    }
    auto res = std::make_shared<http::response<http::string_body>>(r.status, version);
    finish_headers(*res, r);
    res->keep_alive(keep_alive);
    // 204 and 304 have no body, and RFC 9110 §8.6 forbids a Content-Length on a 204.
    if (r.status != http::status::not_modified && r.status != http::status::no_content) {
      res->content_length(r.body.size());
      if (!head) res->body() = std::move(r.body);
    }
    write(res);
  }

  template <class Res>
  void write(std::shared_ptr<Res> res) {
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
      self->release();
      if (ec) return self->close();
      if (!res->keep_alive()) return self->linger();
      self->read();
    });
  }

  // After an answer that ends the connection: stop sending, then read and drop what the
  // client still sends, for a moment, before closing. Closing with unread bytes makes the
  // kernel answer with a reset, which can destroy our answer before the client read it.
  void linger() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.expires_after(std::chrono::seconds(2));
    drain(0);
  }

  void drain(std::size_t so_far) {
    stream_.async_read_some(net::buffer(discard_), [self = shared_from_this(), so_far](beast::error_code ec,
                                                                                       std::size_t n) {
      if (ec || so_far + n > (1u << 20)) return self->close();
      self->drain(so_far + n);
    });
  }

  void close() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.close();
  }

  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::array<char, 4096> discard_{};
  std::optional<http::request_parser<http::string_body>> parser_;
  Service& svc_;
  std::size_t held_ = 0;  // bytes this session counts in reply_bytes_in_flight
};

}  // namespace

HttpServer::HttpServer(net::io_context& ioc, Service& svc) : ioc_(ioc), svc_(svc), acceptor_(net::make_strand(ioc)) {}

unsigned short HttpServer::listen(const std::string& address, unsigned short port) {
  const auto addr = net::ip::make_address(address == "localhost" ? "127.0.0.1" : address);
  tcp::endpoint ep(addr, port);
  acceptor_.open(ep.protocol());
  acceptor_.set_option(net::socket_base::reuse_address(true));
  acceptor_.bind(ep);
  acceptor_.listen(net::socket_base::max_listen_connections);
  accept();
  return acceptor_.local_endpoint().port();
}

void HttpServer::stop_accepting() {
  net::post(acceptor_.get_executor(), [this] {
    beast::error_code ec;
    acceptor_.close(ec);
  });
}

void HttpServer::accept() {
  acceptor_.async_accept(net::make_strand(ioc_), [this](beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
    if (ec) {
      // Out of descriptors or memory (EMFILE, ENFILE, ENOBUFS): accepting again at once
      // would spin; wait a little, and never stop accepting.
      auto t = std::make_shared<net::steady_timer>(acceptor_.get_executor(), std::chrono::milliseconds(100));
      t->async_wait([this, t](beast::error_code) { accept(); });
      return;
    }
    try {
      std::make_shared<Session>(std::move(socket), svc_)->start();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "liqsphd: cannot serve a connection: %s\n", e.what());
    }
    accept();
  });
}

}  // namespace liqsphd
