#include "clients/cli/http_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <cctype>
#include <limits>

namespace liqsph::cli {

namespace beast = boost::beast;
namespace http = beast::http;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;

namespace {

std::string lower(std::string s) {
  for (auto& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

http::verb verb_of(const std::string& method) {
  const http::verb v = http::string_to_verb(method);
  if (v == http::verb::unknown) throw HttpError("unknown HTTP method " + method);
  return v;
}

// One open connection to the server.
struct Connection {
  asio::io_context io;
  beast::tcp_stream stream{io};
  beast::flat_buffer buffer;
  std::string where;

  Connection(const Url& u, std::chrono::milliseconds timeout)
      : where("http://" + u.authority()) {
    beast::error_code ec;
    tcp::resolver resolver(io);
    const auto endpoints = resolver.resolve(u.host, u.port, ec);
    if (ec) throw HttpError("cannot resolve " + where + ": " + ec.message());
    stream.expires_after(timeout);
    stream.connect(endpoints, ec);
    if (ec) throw HttpError("cannot connect to " + where + ": " + ec.message() + " (is liqsphd running there?)");
  }
  ~Connection() {
    beast::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
  }
};

http::request<http::string_body> make_request(const Url& base, const std::string& token, const std::string& method,
                                              const std::string& path, const std::string& body,
                                              const Headers& headers) {
  http::request<http::string_body> req{verb_of(method), base.target(path), 11};
  req.set(http::field::host, base.authority());
  req.set(http::field::user_agent, "liqsph-cli");
  req.set(http::field::connection, "close");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  for (const auto& [name, value] : headers) req.set(name, value);
  if (!body.empty() || method == "POST") {
    req.body() = body;
    if (req.find(http::field::content_type) == req.end()) req.set(http::field::content_type, "application/json");
    req.prepare_payload();
  }
  return req;
}

template <class Fields>
void copy_head(const Fields& fields, HttpResponse& out) {
  for (const auto& f : fields) out.headers[lower(std::string(f.name_string()))] = std::string(f.value());
}

}  // namespace

HttpClient::HttpClient(Url base, std::string token, std::chrono::milliseconds timeout)
    : base_(std::move(base)), token_(std::move(token)), timeout_(timeout) {}

HttpResponse HttpClient::request(const std::string& method, const std::string& path, const std::string& body,
                                 const Headers& headers) const {
  Connection c(base_, timeout_);
  auto req = make_request(base_, token_, method, path, body, headers);
  beast::error_code ec;
  c.stream.expires_after(timeout_);
  http::write(c.stream, req, ec);
  if (ec) throw HttpError("sending " + method + " " + path + " to " + c.where + ": " + ec.message());
  http::response_parser<http::string_body> parser;
  parser.body_limit(std::uint64_t{256} << 20);  // JSON answers; files go through stream()
  http::read(c.stream, c.buffer, parser, ec);
  if (ec) throw HttpError("reading the answer to " + method + " " + path + " from " + c.where + ": " + ec.message());
  HttpResponse out;
  const auto& res = parser.get();
  out.status = static_cast<int>(res.result_int());
  copy_head(res, out);
  out.body = res.body();
  return out;
}

HttpResponse HttpClient::stream(const std::string& path, const Headers& headers,
                                const std::function<bool(const HttpResponse&)>& on_head,
                                const std::function<bool(std::string_view)>& on_data,
                                std::chrono::milliseconds idle) const {
  Connection c(base_, timeout_);
  auto req = make_request(base_, token_, "GET", path, {}, headers);
  beast::error_code ec;
  c.stream.expires_after(timeout_);
  http::write(c.stream, req, ec);
  if (ec) throw HttpError("sending GET " + path + " to " + c.where + ": " + ec.message());

  // Beast's buffer_body: the parser fills a caller-owned buffer and stops with
  // need_buffer whenever it is full (Beast's documented incremental-read pattern).
  http::response_parser<http::buffer_body> parser;
  // "No limit" as the largest one: Beast 1.74 compares a Content-Length against an empty
  // optional limit as larger than it (basic_parser.ipp, `len_ > body_limit_`), so
  // body_limit(boost::none) would refuse every body with a length.
  parser.body_limit(std::numeric_limits<std::uint64_t>::max());
  c.stream.expires_after(timeout_);
  http::read_header(c.stream, c.buffer, parser, ec);
  if (ec) throw HttpError("reading the answer to GET " + path + " from " + c.where + ": " + ec.message());
  HttpResponse head;
  head.status = static_cast<int>(parser.get().result_int());
  copy_head(parser.get(), head);
  if (!on_head(head)) return head;

  char chunk[64 * 1024];
  while (!parser.is_done()) {
    parser.get().body().data = chunk;
    parser.get().body().size = sizeof chunk;
    c.stream.expires_after(idle);
    http::read(c.stream, c.buffer, parser, ec);
    if (ec == http::error::need_buffer) ec = {};
    const std::size_t got = sizeof chunk - parser.get().body().size;
    if (got > 0 && !on_data(std::string_view(chunk, got))) return head;
    if (ec) throw HttpError("the stream of GET " + path + " from " + c.where + " broke off: " + ec.message());
  }
  return head;
}

}  // namespace liqsph::cli
