// liqsphd: the liqsph simulation service.
//   liqsphd [--config FILE] [--KEY VALUE ...]      (keys: deploy/liqsphd.conf)
// Exit codes: 0 after a clean drain (SIGTERM/SIGINT), 2 bad configuration, 3 the data
// directory is in use by another liqsphd, 1 anything else.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include "server/config.hpp"
#include "server/http_server.hpp"
#include "server/service.hpp"

#ifndef LIQSPH_DEFAULT_CASES_DIR
#define LIQSPH_DEFAULT_CASES_DIR "cases"
#endif

namespace {

// One daemon per data directory: two would both "recover" each other's running jobs.
bool lock_data_dir(const std::filesystem::path& dir) {
  const int fd = ::open((dir / "liqsphd.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  return fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;  // held until the process exits
}

void write_port_file(const std::string& path, unsigned short port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << port << "\n";
  }
  std::filesystem::rename(tmp, path);  // readers never see a half-written file
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  liqsphd::Config config;
  try {
    config = liqsphd::load_config(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liqsphd: %s\n", e.what());
    return 2;
  }
  if (config.cases_dir.empty()) config.cases_dir = LIQSPH_DEFAULT_CASES_DIR;
  try {
    std::filesystem::create_directories(config.data_dir / "jobs");
    if (!lock_data_dir(config.data_dir)) {
      std::fprintf(stderr, "liqsphd: %s is in use by another liqsphd\n", config.data_dir.c_str());
      return 3;
    }
    liqsphd::Service svc(config);
    // Crash recovery: whatever was running when the last process died goes back to the
    // queue (its lease died with it: this process holds the directory's lock).
    if (const int n = svc.store.requeue_all_running("daemon restarted; re-queued"); n > 0)
      std::fprintf(stderr, "liqsphd: re-queued %d job(s) that were running\n", n);

    boost::asio::io_context ioc(svc.config.http_threads);
    liqsphd::HttpServer server(ioc, svc);
    const auto port = server.listen(svc.config.address, static_cast<unsigned short>(svc.config.port));
    if (!svc.config.port_file.empty()) write_port_file(svc.config.port_file, port);
    std::fprintf(stderr, "liqsphd: listening on http://%s:%u (data %s, %d worker(s) x %d thread(s))\n",
                 svc.config.address.c_str(), port, svc.config.data_dir.c_str(), svc.config.workers,
                 svc.config.threads_per_worker);
    svc.workers.start();

    std::thread drainer;
    boost::asio::signal_set signals(ioc, SIGINT, SIGTERM);
    signals.async_wait([&](const boost::system::error_code& ec, int sig) {
      if (ec) return;
      std::fprintf(stderr, "liqsphd: signal %d: draining\n", sig);
      svc.draining = true;
      server.stop_accepting();
      // Workers stop at their next progress report and re-queue their jobs; only then
      // does the I/O stop, so status requests are answered while draining.
      drainer = std::thread([&] {
        svc.workers.drain();
        ioc.stop();
      });
    });

    std::vector<std::thread> threads;
    for (int i = 1; i < svc.config.http_threads; ++i) threads.emplace_back([&] { ioc.run(); });
    ioc.run();
    for (auto& t : threads) t.join();
    if (drainer.joinable()) drainer.join();
    std::fprintf(stderr, "liqsphd: stopped\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liqsphd: %s\n", e.what());
    return 1;
  }
}
