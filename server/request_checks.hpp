#pragma once
// The checks every request passes before it is routed or authenticated (issue 8 §4: no
// control from a web page; RFC 9112 framing Beast leaves to us). route() calls them first,
// so a fuzzer feeding route() covers them. In this order:
//  1. Framing: Transfer-Encoding other than exactly "chunked", or with a Content-Length
//     (RFC 9112 §6.1, §6.3); a field that may appear once appearing twice (Host,
//     Authorization, Content-Type, ...). 400, and the connection is closed: where the body
//     ends is in doubt, so nothing after it may be read as a next request.
//  2. Host: HTTP/1.1 without one is 400 (RFC 9112 §3.2). A name this server was not
//     configured under is 421 misdirected-request: a page that rebinds its own DNS name to
//     127.0.0.1 reaches us with its name in Host, and is refused there.
//  3. Origin: a state-changing request (anything but GET, HEAD, OPTIONS) sent by a page of
//     a foreign origin is 403 forbidden-origin. Same-origin (Origin = http(s)://<Host>) and
//     the configured allowed-origins pass. A CORS preflight (OPTIONS with Origin and
//     Access-Control-Request-Method) is answered here: 204 with the CORS headers for an
//     allowed origin, 403 without them for any other.
// add_cors() then marks every answer to an allowed origin (Access-Control-Allow-Origin,
// exposed headers) and adds Vary: Origin whenever origins are configured.
#include <optional>

#include "server/config.hpp"
#include "server/reply.hpp"

namespace liqsphd {

std::optional<Reply> check_request(const Config& cfg, const Request& req);
void add_cors(const Config& cfg, const Request& req, Reply& r);

}  // namespace liqsphd
