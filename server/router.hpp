#pragma once
// route(): one request in, one Reply out. Never throws: an unexpected exception becomes a
// 500 problem, so a connection always gets an answer. The request checks of
// request_checks.hpp (framing, Host, Origin, CORS preflight) come first, before the path
// is matched or the token read; every answer gets the CORS headers its Origin allows.
#include "server/reply.hpp"
#include "server/service.hpp"

namespace liqsphd {

Reply route(Service& svc, const Request& req);

}  // namespace liqsphd
