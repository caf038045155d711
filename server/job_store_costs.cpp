// JobStore: what finished runs cost (issue 10 §4). The cost model (core/studies/cost_model.hpp)
// calibrates on the summaries of the jobs this server completed, newest first; dismissed
// jobs count too, since what they cost does not change when their results are freed.
#include "server/job_store.hpp"
#include "server/job_store_access.hpp"

namespace liqsphd {

std::vector<std::string> JobStore::finished_summaries(int limit) {
  return read("read finished summaries", [&](Db& db) {
    std::vector<std::string> out;
    Stmt q(db, "SELECT summary_json FROM jobs WHERE summary_json != '' AND status IN ('successful', 'dismissed') "
               "ORDER BY n DESC LIMIT ?");
    q.bind(1, static_cast<std::int64_t>(limit));
    while (q.step()) out.push_back(q.text(0));
    return out;
  });
}

}  // namespace liqsphd
