#pragma once
// Errors at the HTTP edge: application/problem+json (RFC 9457). `type` is a URI naming the
// kind of problem: OGC API - Processes' exception URIs where that standard defines one
// (no-such-job, result-not-ready, no-such-process), else /problems/<slug> on this service.
#include <string>

#include <nlohmann/json.hpp>

#include "server/reply.hpp"

namespace liqsphd {

namespace problem_type {
inline constexpr const char* kNoSuchJob = "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-job";
inline constexpr const char* kResultNotReady =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/result-not-ready";
inline constexpr const char* kNoSuchProcess =
    "http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-process";
}  // namespace problem_type

// type: a full URI, or a slug that becomes "/problems/<slug>".
Reply problem(http::status status, const std::string& type, const std::string& title, const std::string& detail,
              nlohmann::json extra = nlohmann::json::object());

}  // namespace liqsphd
