// GET /jobs/{id}/results/plots and /jobs/{id}/results/plots/{name}.svg (issue 11 §2): the
// engineering views of a finished run (api/result_plots.hpp), made from its results.h5 on
// request, as `liqsph plot` makes them.
#include "api/result_plots.hpp"
#include "core/io/results_replay.hpp"
#include "server/problem.hpp"
#include "server/routes.hpp"

namespace liqsphd {

using nlohmann::json;

namespace {

// The views of a finished job, or why there are none.
std::variant<std::vector<liqsph::api::ResultPlot>, Reply> views(Ctx& c, const std::string& id) {
  auto row = visible_job(c, id);
  if (!row) return no_such_job(id);
  if (row->status == "dismissed") return dismissed_job(id);
  if (row->status != "successful" && row->status != "failed")
    return problem(http::status::not_found, problem_type::kResultNotReady, "Result not ready",
                   "job '" + id + "' is " + row->status + "; its plots are made once it has finished");
  liqsph::api::ViewCollector run;
  if (const std::string why = liqsph::io::replay_results(c.svc.executor->job_dir(id) / "results.h5", run); !why.empty())
    return problem(http::status::not_found, problem_type::kResultNotReady, "No results", why);
  return liqsph::api::result_plots(row->case_name, run.probes, run.samples, run.digest);
}

}  // namespace

Reply result_plot_list(Ctx& c, const std::string& id) {
  auto v = views(c, id);
  if (auto* r = std::get_if<Reply>(&v)) return std::move(*r);
  json list = json::array();
  for (const auto& p : std::get<0>(v))
    list.push_back({{"name", p.name},
                    {"href", c.base() + "/jobs/" + id + "/results/plots/" + p.name + ".svg"},
                    {"type", "image/svg+xml"}});
  return json_reply({{"jobID", id}, {"plots", list}});
}

Reply result_plot(Ctx& c, const std::string& id, const std::string& file) {
  auto v = views(c, id);
  if (auto* r = std::get_if<Reply>(&v)) return std::move(*r);
  const std::string name = file.ends_with(".svg") ? file.substr(0, file.size() - 4) : file;
  for (auto& p : std::get<0>(v))
    if (p.name == name) {
      Reply r;
      r.content_type = "image/svg+xml";
      r.body = std::move(p.svg);
      return r;
    }
  return problem(http::status::not_found, "not-found", "No such plot",
                 "GET /jobs/" + id + "/results/plots lists this job's plots");
}

}  // namespace liqsphd
