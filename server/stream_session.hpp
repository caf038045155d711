#pragma once
// StreamSession: one live event stream (SSE, or NDJSON with ?format=ndjson) over a chunked
// HTTP/1.1 response. It replays the job's event log after Last-Event-ID, then follows the
// job through an EventHub subscription; every event carries its per-job sequence number as
// its id. A comment heartbeat keeps proxies from timing the stream out. The stream ends
// (terminating chunk, then close) after the job's "end" event.
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>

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
  void replay();  // from the store, everything after last_sent_
  void append(std::int64_t seq, const std::string& type, const std::string& data);
  void flush();
  void arm_heartbeat();
  void watch_peer();
  void close();

  boost::beast::tcp_stream stream_;
  Service& svc_;
  StreamStart start_;
  boost::beast::flat_buffer in_;
  boost::asio::steady_timer heartbeat_;
  std::shared_ptr<Subscription> sub_;
  std::int64_t last_sent_ = 0;
  std::string out_, writing_;
  // ready_: the replay is done; live events wait in the queue until then, or they would
  // advance last_sent_ past events the replay has yet to send.
  bool in_flight_ = false, ended_ = false, closed_ = false, ready_ = false;
  std::shared_ptr<std::atomic<bool>> wake_flag_ = std::make_shared<std::atomic<bool>>(false);
};

}  // namespace liqsphd
