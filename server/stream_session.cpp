#include "server/stream_session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include <cstdio>

#include "server/job_json.hpp"

namespace liqsphd {

namespace beast = boost::beast;
namespace net = boost::asio;

StreamSession::StreamSession(beast::tcp_stream&& stream, Service& svc, StreamStart start, beast::flat_buffer&& buf)
    : stream_(std::move(stream)), svc_(svc), start_(std::move(start)), in_(std::move(buf)),
      heartbeat_(stream_.get_executor()), last_sent_(start_.after) {
  ++svc_.metrics.open_streams;
}

StreamSession::~StreamSession() {
  if (sub_) svc_.hub.unsubscribe(start_.job_id, sub_);
  --svc_.metrics.open_streams;
}

void StreamSession::start() {
  // Subscribe before replaying: an event published meanwhile is then both in the queue and
  // (maybe) in the replay, and last_sent_ drops the duplicate, so none falls in between.
  sub_ = svc_.hub.subscribe(start_.job_id, svc_.config.limits.stream_queue);
  std::weak_ptr<StreamSession> weak = weak_from_this();
  auto flag = wake_flag_;
  auto ex = stream_.get_executor();
  sub_->set_notify([weak, flag, ex] {
    // One pending wake-up at most, whatever the event rate: the solver thread only posts.
    if (flag->exchange(true)) return;
    net::post(ex, [weak] {
      if (auto self = weak.lock()) self->on_wake();
    });
  });
  std::string head =
      "HTTP/1.1 200 OK\r\nServer: liqsphd\r\nContent-Type: " +
      std::string(start_.ndjson ? "application/x-ndjson" : "text/event-stream; charset=utf-8") +
      "\r\nCache-Control: no-cache\r\nX-Accel-Buffering: no\r\nConnection: close\r\nTransfer-Encoding: chunked\r\n\r\n";
  writing_.clear();
  out_ = start_.ndjson ? "" : "retry: 2000\n\n";
  net::dispatch(ex, [self = shared_from_this(), head = std::move(head)]() mutable {
    self->in_flight_ = true;
    self->writing_ = std::move(head);
    net::async_write(self->stream_, net::buffer(self->writing_), [self](beast::error_code ec, std::size_t) {
      self->in_flight_ = false;
      if (ec) return self->close();
      self->replay();
      self->ready_ = true;
      self->arm_heartbeat();
      self->watch_peer();
      self->on_wake();
    });
  });
}

void StreamSession::append(std::int64_t seq, const std::string& type, const std::string& data) {
  if (seq <= last_sent_ || ended_) return;
  last_sent_ = seq;
  if (start_.ndjson)
    out_ += "{\"id\":" + std::to_string(seq) + ",\"event\":\"" + type + "\",\"data\":" + data + "}\n";
  else
    out_ += "id: " + std::to_string(seq) + "\nevent: " + type + "\ndata: " + data + "\n\n";
  if (type == "end") ended_ = true;
}

void StreamSession::replay() {
  for (;;) {
    const auto events = svc_.store.events_after(start_.job_id, last_sent_, 500);
    // Only the newest progress event of a replayed batch is worth sending.
    std::size_t last_progress = events.size();
    for (std::size_t i = 0; i < events.size(); ++i)
      if (events[i].type == "progress") last_progress = i;
    for (std::size_t i = 0; i < events.size(); ++i) {
      if (events[i].type == "progress" && i != last_progress) {
        last_sent_ = std::max(last_sent_, events[i].seq);
        continue;
      }
      append(events[i].seq, events[i].type, events[i].data);
    }
    if (events.size() < 500 || ended_) break;
  }
  if (!ended_) {
    // A job that ended without an "end" event in its log still ends its streams.
    auto row = svc_.store.get(start_.job_id);
    if (!row || is_terminal(row->status)) {
      auto more = svc_.store.events_after(start_.job_id, last_sent_, 1000);
      for (const auto& e : more) append(e.seq, e.type, e.data);
      if (!ended_) append(last_sent_ + 1, "end", "{\"status\":\"" + (row ? row->status : std::string("unknown")) + "\"}");
    }
  }
}

void StreamSession::on_wake() {
  wake_flag_->store(false);
  if (closed_ || !ready_) return;
  auto batch = sub_->take();
  if (batch.overflowed) {
    replay();
  } else {
    for (const auto& e : batch.events) {
      // Behind the log (events shed from the queue): read the gap back from the store.
      if (e.seq > last_sent_ + 1 && e.type != "progress") replay();
      append(e.seq, e.type, e.data);
    }
  }
  flush();
}

void StreamSession::flush() {
  if (in_flight_ || closed_ || (out_.empty() && !ended_)) return;
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", out_.size());
  writing_.clear();
  if (!out_.empty()) writing_ = size + out_ + "\r\n";
  out_.clear();
  const bool last = ended_;
  if (last) writing_ += "0\r\n\r\n";
  in_flight_ = true;
  // A client that stops reading for this long is dropped; until then its socket buffer
  // and queue absorb the stream, never the solver.
  stream_.expires_after(std::chrono::seconds(60));
  net::async_write(stream_, net::buffer(writing_), [self = shared_from_this(), last](beast::error_code ec, std::size_t) {
    self->in_flight_ = false;
    self->stream_.expires_never();
    if (ec || last) return self->close();
    self->flush();
  });
}

void StreamSession::arm_heartbeat() {
  heartbeat_.expires_after(std::chrono::milliseconds(static_cast<long>(svc_.config.heartbeat_s * 1000)));
  heartbeat_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (ec || self->closed_) return;
    if (self->out_.empty() && !self->in_flight_)
      self->out_ = self->start_.ndjson ? "{\"event\":\"heartbeat\"}\n" : ": heartbeat\n\n";
    self->flush();
    self->arm_heartbeat();
  });
}

// The client never sends anything after its request; a read completes only when it goes
// away, which frees the stream's slot at once rather than at the next write.
void StreamSession::watch_peer() {
  stream_.socket().async_read_some(in_.prepare(512), [self = shared_from_this()](beast::error_code ec, std::size_t n) {
    if (ec) return self->close();
    self->in_.consume(n);
    self->watch_peer();
  });
}

void StreamSession::close() {
  if (closed_) return;
  closed_ = true;
  heartbeat_.cancel();
  beast::error_code ec;
  stream_.socket().shutdown(net::socket_base::shutdown_both, ec);
  stream_.close();
}

}  // namespace liqsphd
