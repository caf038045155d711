#include "server/stream_session.hpp"

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>

#include <cstdio>

#include "server/job_json.hpp"

namespace liqsphd {

namespace beast = boost::beast;
namespace net = boost::asio;

namespace {

constexpr int kBatch = 500;  // events a log read returns at most

// The attempt as a member of an SSE event's data object (an SSE client sees only data),
// unless the object already names one (the "running" status event does).
std::string with_attempt(const std::string& type, const std::string& data, int attempt) {
  if (data.empty() || data[0] != '{') return data;
  if (type == "status" && data.find("\"attempt\"") != std::string::npos) return data;
  const std::string member = "\"attempt\":" + std::to_string(attempt);
  if (data.size() >= 2 && data.find_first_not_of(" \t\r\n", 1) == data.size() - 1) return "{" + member + "}";
  return "{" + member + "," + data.substr(1);
}

}  // namespace

StreamSession::StreamSession(beast::tcp_stream&& stream, Service& svc, StreamStart start, beast::flat_buffer&& buf)
    : stream_(std::move(stream)), svc_(svc), start_(std::move(start)), in_(std::move(buf)),
      heartbeat_(stream_.get_executor()), budget_(svc_.config.limits.stream_buffer_bytes),
      stall_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(svc_.config.limits.stream_stall_timeout_s))),
      last_sent_(start_.after) {
  ++svc_.metrics.open_streams;
}

StreamSession::~StreamSession() {
  if (sub_) svc_.hub.unsubscribe(start_.job_id, sub_);
  --svc_.metrics.open_streams;
}

void StreamSession::start() {
  // A fixed send buffer: the kernel's autotuning would otherwise let each stalled client
  // pin megabytes of socket memory (and the CPU that copied them there).
  in_.consume(in_.size());
  in_.shrink_to_fit();  // the request's read buffer (64 KiB) is not needed any more
  beast::error_code ec;
  stream_.socket().set_option(net::socket_base::send_buffer_size(static_cast<int>(std::min<std::size_t>(budget_, 1 << 20))), ec);
  // Subscribe before reading the log: an event published meanwhile is then both in the
  // queue and (maybe) in the log read, and last_sent_ drops the duplicate.
  sub_ = svc_.hub.subscribe(start_.job_id, svc_.config.limits.stream_queue, budget_);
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
      "\r\nCache-Control: no-cache\r\nX-Accel-Buffering: no\r\n" + start_.extra_headers +  // CORS (router.cpp)
      "Connection: close\r\nTransfer-Encoding: chunked\r\n\r\n";
  // retry: how long an SSE client waits before it reconnects with Last-Event-ID.
  out_ = start_.ndjson ? "" : "retry: 2000\n\n";
  net::dispatch(ex, [self = shared_from_this(), head = std::move(head)]() mutable {
    self->in_flight_ = true;
    self->writing_ = std::move(head);
    self->stream_.expires_after(self->stall_);
    net::async_write(self->stream_, net::buffer(self->writing_), [self](beast::error_code ec, std::size_t) {
      self->in_flight_ = false;
      self->stream_.expires_never();
      if (ec) return self->close();
      self->writing_.clear();
      self->ready_ = true;
      self->arm_heartbeat();
      self->watch_peer();
      self->pull();
      self->flush();
    });
  });
}

bool StreamSession::append(std::int64_t seq, const std::string& type, const std::string& data, int attempt) {
  if (ended_) return true;
  if (seq > 0 && seq <= last_sent_) return true;
  // Sure not to fit (the envelope adds less than 64 bytes): not worth formatting.
  if (out_.size() + data.size() > budget_ && !(out_.empty() && !in_flight_)) return false;
  std::string text;
  const std::string id = seq > 0 ? std::to_string(seq) : "";
  if (start_.ndjson) {
    text = "{" + (id.empty() ? std::string() : "\"id\":" + id + ",") + "\"event\":\"" + type +
           "\",\"attempt\":" + std::to_string(attempt) + ",\"data\":" + data + "}\n";
  } else {
    text = (id.empty() ? std::string() : "id: " + id + "\n") + "event: " + type + "\ndata: " +
           with_attempt(type, data, attempt) + "\n\n";
  }
  // Within the budget; or, with nothing buffered and nothing being written, one event of
  // any size (bounded by max-event-bytes): a session never holds two events past its budget.
  if (out_.size() + text.size() > budget_ && !(out_.empty() && !in_flight_)) return false;
  out_ += text;
  if (seq > 0) last_sent_ = std::max(last_sent_, seq);
  if (type == "end") ended_ = true;
  return true;
}

void StreamSession::go_behind() {
  if (behind_) return;
  behind_ = true;
  behind_since_ = std::chrono::steady_clock::now();
  sub_->pause();  // until the log is caught up, the queue would only hold copies of it
}

void StreamSession::pull() {
  try {
    read_log();
  } catch (const std::exception& e) {
    // The log could not be read (say, a lock held past busy_timeout): end this stream, not
    // the daemon; the client resumes with Last-Event-ID.
    std::fprintf(stderr, "liqsphd: stream of job %s closed: %s\n", start_.job_id.c_str(), e.what());
    close();
  }
}

void StreamSession::read_log() {
  bool full = false;
  while (!full && behind_ && !ended_ && !closed_ && out_.size() < budget_) {
    if (caught_up_once_ && std::chrono::steady_clock::now() - behind_since_ > stall_) {
      // Reading, but behind the live stream for too long: tell it how to resume, then go.
      const auto resume = std::to_string(last_sent_);
      out_ += start_.ndjson ? "{\"event\":\"dropped\",\"data\":{\"reason\":\"too far behind\",\"resume_after\":" +
                                  resume + "}}\n"
                            : ": dropped: too far behind; reconnect with Last-Event-ID: " + resume +
                                  "\nevent: dropped\ndata: {\"reason\":\"too far behind\",\"resume_after\":" + resume +
                                  "}\n\n";
      ended_ = true;
      return;
    }
    // Queue again before reading: whatever is published from here on is in the queue, so
    // a read that finds nothing new leaves no gap between the log and the queue.
    sub_->resume();
    const auto events = svc_.store.events_after(start_.job_id, last_sent_, kBatch, budget_ - out_.size());
    if (events.empty()) return caught_up();
    // Only the newest progress event of a batch is worth sending.
    std::size_t last_progress = events.size();
    for (std::size_t i = 0; i < events.size(); ++i)
      if (events[i].type == "progress") last_progress = i;
    for (std::size_t i = 0; i < events.size() && !ended_; ++i) {
      const auto& e = events[i];
      if (e.type == "progress" && i != last_progress) {
        last_sent_ = std::max(last_sent_, e.seq);
        continue;
      }
      if (!append(e.seq, e.type, e.data, e.attempt)) {
        full = true;  // the rest waits for the socket to take what is buffered
        break;
      }
    }
  }
  // Still behind with a full buffer: quiet until the socket has taken some of it.
  if (behind_ && !closed_) sub_->pause();
}

void StreamSession::caught_up() {
  behind_ = false;
  caught_up_once_ = true;
  if (!ended_) {
    // A job that is over ends its stream even when its end is not ahead in the log.
    auto row = svc_.store.get(start_.job_id);
    if (!row || is_terminal(row->status)) {
      job_over_ = true;
      const auto ends = svc_.store.events_of(start_.job_id, -1, "end");
      if (!ends.empty() && ends.back().seq <= last_sent_) {
        // Last-Event-ID at or past the end: the real end again, with its real id.
        const auto& e = ends.back();
        last_sent_ = e.seq - 1;
        if (!append(e.seq, e.type, e.data, e.attempt)) {
          // No room yet: the next pull reads it from the log like any other event.
          behind_ = true;
          sub_->pause();
          return;
        }
      } else if (ends.empty() && row) {
        // The status can be terminal a moment before the worker logs the end; wait for it
        // on the queue and give up at the next heartbeat (end_without_live_event).
      } else if (!row) {
        end_without_live_event();
      }
    }
  }
  on_wake();  // what was queued during the last read
}

// The job is over and its log holds no end: close with its status, without inventing an id.
void StreamSession::end_without_live_event() {
  if (ended_) return;
  auto row = svc_.store.get(start_.job_id);
  // (No room yet: the next heartbeat tries again.)
  append(0, "end", "{\"status\":\"" + (row ? row->status : std::string("unknown")) + "\"}",
         row ? row->attempts : 0);
}

void StreamSession::on_wake() {
  wake_flag_->store(false);
  if (closed_ || !ready_ || behind_ || ended_) return flush();
  auto batch = sub_->take();
  if (batch.missed) {
    go_behind();
  } else {
    for (const auto& e : batch.events) {
      if (e->seq <= last_sent_ && e->type == "end") {
        // Live, not yet ended, and an end at or before Last-Event-ID: the client asked
        // for events past the end. Send the real one again, with its real id.
        last_sent_ = e->seq - 1;
        if (e->attempt < 0 || !append(e->seq, e->type, e->data, e->attempt)) go_behind();  // then from the log
        break;
      }
      if (e->seq <= last_sent_) continue;
      // A gap (events the hub never saw, e.g. a claim's status), an attempt the hub does
      // not know, or a full buffer: the log has it all.
      if (e->seq != last_sent_ + 1 || e->attempt < 0 || !append(e->seq, e->type, e->data, e->attempt)) {
        go_behind();
        break;
      }
    }
  }
  if (behind_) pull();
  flush();
}

void StreamSession::flush() {
  if (in_flight_ || closed_ || !ready_ || (out_.empty() && !ended_)) return;
  char size[32];
  std::snprintf(size, sizeof size, "%zx\r\n", out_.size());
  writing_.clear();
  if (!out_.empty()) writing_.append(size).append(out_).append("\r\n");
  out_.clear();
  // One large event can grow a buffer past the budget: give such capacity back at once.
  if (out_.capacity() > 2 * budget_) std::string().swap(out_);
  last_chunk_ = ended_;
  if (last_chunk_) writing_ += "0\r\n\r\n";
  written_ = 0;
  in_flight_ = true;
  write_some();
}

// Piece by piece, so that the stall timeout measures progress: a client that reads slowly
// but steadily keeps its stream, one that reads nothing for stream-stall-timeout loses it.
void StreamSession::write_some() {
  stream_.expires_after(stall_);
  stream_.async_write_some(net::buffer(writing_.data() + written_, writing_.size() - written_),
                           [self = shared_from_this()](beast::error_code ec, std::size_t n) {
                             if (ec) {
                               self->in_flight_ = false;
                               return self->close();
                             }
                             self->written_ += n;
                             if (self->written_ < self->writing_.size()) return self->write_some();
                             self->in_flight_ = false;
                             self->stream_.expires_never();
                             if (self->last_chunk_) return self->close();
                             if (self->writing_.capacity() > 2 * self->budget_) std::string().swap(self->writing_);
                             if (self->behind_) self->pull();
                             self->flush();
                           });
}

void StreamSession::arm_heartbeat() {
  heartbeat_.expires_after(std::chrono::milliseconds(static_cast<long>(svc_.config.heartbeat_s * 1000)));
  heartbeat_.async_wait([self = shared_from_this()](beast::error_code ec) {
    if (ec || self->closed_) return;
    try {
      if (self->job_over_ && !self->behind_) self->end_without_live_event();
    } catch (const std::exception&) {
      return self->close();
    }
    if (self->out_.empty() && !self->in_flight_ && !self->ended_)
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
  if (sub_) sub_->pause();
  beast::error_code ec;
  stream_.socket().shutdown(net::socket_base::shutdown_both, ec);
  stream_.close();
}

}  // namespace liqsphd
