#include "server/study_stream_session.hpp"

#include <boost/asio/write.hpp>

#include <algorithm>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/study_table.hpp"
#include "server/job_json.hpp"
#include "server/study_state.hpp"

namespace liqsphd {

namespace beast = boost::beast;
namespace net = boost::asio;
using nlohmann::json;

namespace {
constexpr auto kPoll = std::chrono::milliseconds(500);
}

StudyStreamSession::StudyStreamSession(beast::tcp_stream&& stream, Service& svc, StreamStart start)
    : stream_(std::move(stream)), svc_(svc), start_(std::move(start)), timer_(stream_.get_executor()),
      last_sent_(start_.after) {
  ++svc_.metrics.open_streams;
}

StudyStreamSession::~StudyStreamSession() { --svc_.metrics.open_streams; }

void StudyStreamSession::start() {
  std::string head =
      "HTTP/1.1 200 OK\r\nServer: liqsphd\r\nContent-Type: text/event-stream; charset=utf-8\r\n"
      "Cache-Control: no-cache\r\nX-Accel-Buffering: no\r\n" +
      start_.extra_headers + "Connection: close\r\nTransfer-Encoding: chunked\r\n\r\n";
  writing_ = std::move(head);
  in_flight_ = true;
  out_ = "retry: 2000\n\n";
  stream_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(svc_.config.limits.stream_stall_timeout_s)));
  net::async_write(stream_, net::buffer(writing_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->in_flight_ = false;
    self->stream_.expires_never();
    if (ec) return self->close();
    self->writing_.clear();
    self->watch_peer();
    self->poll();
  });
}

void StudyStreamSession::append(std::int64_t id, const std::string& type, const std::string& data) {
  if (ended_) return;
  out_ += (id > 0 ? "id: " + std::to_string(id) + "\n" : std::string()) + "event: " + type + "\ndata: " + data + "\n\n";
  if (id > 0) last_sent_ = std::max(last_sent_, id);
  if (type == "end") ended_ = true;
}

void StudyStreamSession::poll() {
  if (closed_) return;
  try {
    const auto row = svc_.store.get_study(start_.study_id);
    if (!row) {
      append(0, "end", R"({"status":"unknown"})");
      return flush();
    }
    const auto members = svc_.store.study_members(start_.study_id);
    // the finished ones in the order they finished: that order fixes the ids
    std::vector<const StudyMemberRow*> done;
    for (const auto& m : members) {
      const std::string& s = m.job.status;
      if (is_terminal(s)) {
        done.push_back(&m);
      } else if (member_status_[m.job.id] != s) {
        member_status_[m.job.id] = s;
        if (s == "running")
          append(0, "status", json{{"member", m.member}, {"jobID", m.job.id}, {"status", s}}.dump());
      }
    }
    std::sort(done.begin(), done.end(), [](const StudyMemberRow* a, const StudyMemberRow* b) {
      return a->job.finished != b->job.finished ? a->job.finished < b->job.finished : a->member < b->member;
    });
    const auto n = static_cast<std::int64_t>(members.size());
    const bool over = row->dismissed || static_cast<std::int64_t>(done.size()) == n;
    const bool news = static_cast<std::int64_t>(done.size()) > last_sent_ || over;
    if (news) {
      const StudyState st = study_state(svc_, *row, start_.base);
      const json table = liqsph::api::study_table_json(st.study, st.rows);
      const std::int64_t first = last_sent_ + 1;
      for (std::int64_t k = first; k <= static_cast<std::int64_t>(done.size()); ++k) {
        const StudyMemberRow& m = *done[static_cast<std::size_t>(k - 1)];
        json e{{"member", m.member}, {"jobID", m.job.id}, {"status", m.job.status},
               {"axis_values", json::parse(m.axis_values_json)}, {"row", nullptr}};
        for (const json& r : table["members"])
          if (r["member"] == m.member) e["row"] = r;
        member_status_[m.job.id] = m.job.status;
        append(k, "member", e.dump());
      }
      if (over) {
        std::string status = row->dismissed ? "dismissed" : "successful";
        for (const auto& m : members)
          if (!row->dismissed && m.job.status != "successful") status = "failed";
        append(n + 1, "end",
               json{{"status", status}, {"analysis", table["analysis"]}, {"pareto", table["pareto"]}}.dump());
      }
    }
  } catch (const std::exception& e) {
    // the store could not be read: end this stream, not the daemon; the client resumes
    std::fprintf(stderr, "liqsphd: stream of study %s closed: %s\n", start_.study_id.c_str(), e.what());
    return close();
  }
  if (out_.empty() && !in_flight_ && std::chrono::steady_clock::now() - last_write_ >
                                         std::chrono::duration<double>(svc_.config.heartbeat_s))
    out_ = ": heartbeat\n\n";
  if (out_.size() > svc_.config.limits.stream_buffer_bytes) return close();  // reconnect with Last-Event-ID
  flush();
  if (!ended_) arm_timer();
}

void StudyStreamSession::arm_timer() {
  timer_.expires_after(kPoll);
  timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (!ec) self->poll();
  });
}

void StudyStreamSession::flush() {
  if (in_flight_ || closed_ || (out_.empty() && !ended_)) return;
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", out_.size());
  writing_.clear();
  if (!out_.empty()) writing_.append(size).append(out_).append("\r\n");
  out_.clear();
  last_chunk_ = ended_;
  if (last_chunk_) writing_ += "0\r\n\r\n";
  in_flight_ = true;
  last_write_ = std::chrono::steady_clock::now();
  stream_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(svc_.config.limits.stream_stall_timeout_s)));
  net::async_write(stream_, net::buffer(writing_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->in_flight_ = false;
    self->stream_.expires_never();
    if (ec || self->last_chunk_) return self->close();
    self->flush();
  });
}

// The client sends nothing after its request; a read completes only when it goes away.
void StudyStreamSession::watch_peer() {
  stream_.socket().async_read_some(net::buffer(peer_byte_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) return self->close();
    self->watch_peer();
  });
}

void StudyStreamSession::close() {
  if (closed_) return;
  closed_ = true;
  timer_.cancel();
  beast::error_code ec;
  stream_.socket().shutdown(net::socket_base::shutdown_both, ec);
  stream_.close();
}

}  // namespace liqsphd
