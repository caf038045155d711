#pragma once
// StreamSession: one live event stream (SSE, or NDJSON with ?format=ndjson) over a chunked
// HTTP/1.1 response. It replays the job's event log after Last-Event-ID, then follows the
// job through an EventHub subscription; every event carries its per-job sequence number as
// its id and the run attempt that emitted it. The stream ends (terminating chunk, then
// close) after the job's "end" event.
//
// Memory and CPU stay bounded whatever the client does. The session holds at most
// `stream-buffer-bytes` of formatted events (plus the chunk being written, plus one event):
// a client that cannot take more is "behind", its subscription goes quiet, and the log is
// read back in byte-bounded batches only when its socket has taken what was sent (pull,
// not push). A write that makes no progress for `stream-stall-timeout` closes the stream;
// a client behind the live stream for that long (but still reading) is told to reconnect
// with Last-Event-ID and closed. Either way it resumes from the log without loss.
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>

#include <chrono>
#include <memory>
#include <string>

#include "server/reply.hpp"
#include "server/service.hpp"

namespace liqsphd {

class StreamSession : public std::enable_shared_from_this<StreamSession> {
 public:
  StreamSession(boost::beast::tcp_stream&& stream, Service& svc, StreamStart start, boost::beast::flat_buffer&& buf);
  ~StreamSession();
  void start();

 private:
  void on_wake();
  void go_behind();
  void pull();      // behind: the log after last_sent_, as much as the buffer has room for
  void read_log();  // pull() without its guard against a failing store
  void caught_up();  // the log is sent: a job that is over ends its stream here
  void end_without_live_event();
  // False when it does not fit the buffer (nothing appended). seq <= 0: no id (not a log event).
  bool append(std::int64_t seq, const std::string& type, const std::string& data, int attempt);
  void flush();
  void write_some();
  void arm_heartbeat();
  void watch_peer();
  void close();

  boost::beast::tcp_stream stream_;
  Service& svc_;
  StreamStart start_;
  boost::beast::flat_buffer in_;
  boost::asio::steady_timer heartbeat_;
  std::shared_ptr<Subscription> sub_;
  std::size_t budget_;
  std::chrono::steady_clock::duration stall_;
  std::int64_t last_sent_ = 0;
  std::string out_, writing_;
  std::size_t written_ = 0;  // of writing_
  // ready_: the head is written. behind_: events are read from the log, not the queue;
  // caught_up_once_: the replay had reached the live stream once (only falling behind after
  // that counts as slow). job_over_: the job is terminal but its log has no end to send.
  bool in_flight_ = false, last_chunk_ = false, ended_ = false, closed_ = false, ready_ = false;
  bool behind_ = true, caught_up_once_ = false, job_over_ = false;
  std::chrono::steady_clock::time_point behind_since_;
  std::shared_ptr<std::atomic<bool>> wake_flag_ = std::make_shared<std::atomic<bool>>(false);
};

}  // namespace liqsphd
