#pragma once
// Cancellation of a run in its set-up and output phases, where no progress callback runs:
// run_case installs RunControl::cancel_requested for the calling thread (CancelScope), and
// the long loops of the set-up (particle fill, particle placement, probe set-up) and of the
// outputs (probe sampling, snapshot gathering) call poll_cancel(), which throws
// RunCancelled when the hook says so. run_case turns that into RunOutcome::Cancelled.
//
// The hook is thread-local on purpose: poll_cancel() on any other thread (an OpenMP worker
// of a parallel region, where a throw would terminate) sees no hook and does nothing. Call
// it only outside parallel regions.
#include <functional>
#include <stdexcept>

namespace liqsph {

class RunCancelled : public std::runtime_error {
 public:
  RunCancelled() : std::runtime_error("cancelled") {}
};

namespace detail {
inline thread_local const std::function<bool()>* cancel_hook = nullptr;
}

// Throws RunCancelled when the calling thread's run has been asked to stop. Cheap (one
// pointer test) when no hook is installed; callers poll every few thousand items.
inline void poll_cancel() {
  const auto* hook = detail::cancel_hook;
  if (hook && *hook && (*hook)()) throw RunCancelled();
}

// Installs `hook` for the calling thread for its lifetime (nested scopes restore the outer one).
class CancelScope {
 public:
  explicit CancelScope(const std::function<bool()>& hook) : saved_(detail::cancel_hook) {
    detail::cancel_hook = hook ? &hook : nullptr;
  }
  ~CancelScope() { detail::cancel_hook = saved_; }
  CancelScope(const CancelScope&) = delete;
  CancelScope& operator=(const CancelScope&) = delete;

 private:
  const std::function<bool()>* saved_;
};

}  // namespace liqsph
