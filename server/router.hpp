#pragma once
// route(): one request in, one Reply out. Never throws: an unexpected exception becomes a
// 500 problem, so a connection always gets an answer.
#include "server/reply.hpp"
#include "server/service.hpp"

namespace liqsphd {

Reply route(Service& svc, const Request& req);

}  // namespace liqsphd
