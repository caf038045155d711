#pragma once
// A stored study as the service sees it (issue 10): its members' jobs, their statuses and
// the rows of those that finished, each row's quantities recomputed from the member's
// results.h5. Shared by GET /studies/{id} (routes_studies.cpp) and its event stream
// (study_stream_session.cpp).
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/study_spec.hpp"
#include "api/study_table.hpp"
#include "server/job_store.hpp"
#include "server/service.hpp"

namespace liqsphd {

// A stored study, its members' jobs and the rows of those that finished.
struct StudyState {
  liqsph::api::Study study;
  nlohmann::json list = nlohmann::json::array();
  std::vector<liqsph::api::MemberResult> rows;
  std::map<std::string, int> count;
  int members = 0;
};

// `base` ("http://host") prefixes the members' links.
StudyState study_state(Service& svc, const StudyRow& row, const std::string& base);

}  // namespace liqsphd
