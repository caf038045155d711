#include "server/problem.hpp"

#include "api/status_json.hpp"

namespace liqsphd {

Reply problem(http::status status, const std::string& type, const std::string& title, const std::string& detail,
              nlohmann::json extra) {
  nlohmann::json j = std::move(extra);
  j["type"] = type.find(':') == std::string::npos ? "/problems/" + type : type;
  j["title"] = title;
  j["status"] = static_cast<int>(status);
  j["detail"] = detail;
  Reply r;
  r.status = status;
  r.content_type = "application/problem+json";
  r.body = liqsph::api::dump(j);
  return r;
}

}  // namespace liqsphd
