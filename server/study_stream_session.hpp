#pragma once
// StudyStreamSession: GET /studies/{id}/events (issue 10 §1), a Server-Sent Events stream of
// a study's progress. Its events are derived from the store, which it polls (every
// study-poll interval, 0.5 s) rather than subscribes to: a study is its members' jobs.
//   event: member   id: k      the k-th member to finish (ordered by finish time, then member
//                              index): its status, axis values and its row of the table
//   event: status   (no id)    a member started running
//   event: end      id: n + 1  every member has finished (or the study was dismissed): the
//                              study's status and the table's analysis, Pareto fronts
// The ids are fixed by what is stored, so a client reconnecting with Last-Event-ID k gets
// the completions after the k-th, and nothing is lost across a daemon restart. The stream
// closes after "end". A client that lets more than stream-buffer-bytes pile up is closed
// and reconnects with its Last-Event-ID.
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>

#include <chrono>
#include <map>
#include <memory>
#include <string>

#include "server/reply.hpp"
#include "server/service.hpp"

namespace liqsphd {

class StudyStreamSession : public std::enable_shared_from_this<StudyStreamSession> {
 public:
  StudyStreamSession(boost::beast::tcp_stream&& stream, Service& svc, StreamStart start);
  ~StudyStreamSession();
  void start();

 private:
  void poll();        // read the store, append what is new
  void arm_timer();
  void append(std::int64_t id, const std::string& type, const std::string& data);
  void flush();
  void watch_peer();
  void close();

  boost::beast::tcp_stream stream_;
  Service& svc_;
  StreamStart start_;
  boost::asio::steady_timer timer_;
  std::chrono::steady_clock::time_point last_write_;
  std::int64_t last_sent_ = 0;
  std::map<std::string, std::string> member_status_;  // job id -> last status seen
  std::string out_, writing_;
  char peer_byte_[64];
  bool in_flight_ = false, ended_ = false, last_chunk_ = false, closed_ = false;
};

}  // namespace liqsphd
