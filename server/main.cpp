// liqsphd: the liqsph simulation service.
//   liqsphd [--config FILE] [--KEY VALUE ...]      (keys: deploy/liqsphd.conf)
//   liqsphd --help | -h | --version               (exit 0)
// Exit codes: 0 after a clean drain (SIGTERM/SIGINT), 2 bad configuration, 3 the data
// directory is in use by another liqsphd, 4 the data directory or its database cannot be
// used (read-only, no permission, damaged, job folders without their database), 1 anything
// else. Once it serves, no request and no fault of a job makes it exit: handlers that throw
// are caught where they run, and the I/O threads go on.
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <thread>

#include "core/io/hdf5_handles.hpp"
#include "core/sim/openmp_runtime.hpp"
#include "server/config.hpp"
#include "server/http_server.hpp"
#include "server/service.hpp"
#include "server/startup.hpp"

#ifndef LIQSPH_VERSION
#define LIQSPH_VERSION "unknown"
#endif
#ifndef LIQSPH_DEFAULT_CASES_DIR
#define LIQSPH_DEFAULT_CASES_DIR "cases"
#endif

namespace {

void write_port_file(const std::string& path, unsigned short port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write the port file " + tmp + ": " + std::strerror(errno));
    out << port << "\n";
  }
  std::filesystem::rename(tmp, path);  // readers never see a half-written file
}

// One I/O thread: an exception escaping a handler (std::bad_alloc while building a reply,
// say) costs that one connection, never the process.
void serve(boost::asio::io_context& ioc, double db_patience_s) {
  liqsphd::JobStore::Patience patience(db_patience_s);
  for (;;) {
    try {
      ioc.run();
      return;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "liqsphd: request handler failed: %s\n", e.what());
    } catch (...) {
      std::fprintf(stderr, "liqsphd: request handler failed\n");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  liqsph::adopt_bounded_openmp_wait(argv);  // first: it may restart the program
  std::signal(SIGPIPE, SIG_IGN);
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit makes write() fail (EFBIG), not kill us
  liqsph::io::skip_hdf5_teardown_at_exit();
  switch (liqsphd::find_meta_flag(argc, argv)) {
    case liqsphd::MetaFlag::Help:
      std::fputs(liqsphd::usage_text(), stdout);
      return 0;
    case liqsphd::MetaFlag::Version:
      std::printf("liqsphd %s\n", LIQSPH_VERSION);
      return 0;
    case liqsphd::MetaFlag::None:
      break;
  }
  liqsphd::Config config;
  try {
    config = liqsphd::load_config(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liqsphd: %s (liqsphd --help for the usage)\n", e.what());
    return 2;
  }
  if (config.cases_dir.empty()) config.cases_dir = LIQSPH_DEFAULT_CASES_DIR;
  try {
    liqsphd::prepare_data_dir(config.data_dir);
    std::unique_ptr<liqsphd::Service> owned;
    try {
      liqsphd::DiskGuard disk(config.data_dir, config.min_free_bytes);
      if (disk.free_bytes() < 2 * liqsphd::DiskGuard::kReserveBytes && disk.release_reserve())
        std::fprintf(stderr, "liqsphd: the disk is full: released the space reserve to open the database\n");
      try {
        owned = std::make_unique<liqsphd::Service>(config);
      } catch (const liqsphd::DbError& e) {
        // Only room can help: a lock held elsewhere, say, keeps the reserve.
        if (e.busy() || e.corrupt() || !disk.release_reserve()) throw;
        std::fprintf(stderr, "liqsphd: released the space reserve to open the database\n");
        owned = std::make_unique<liqsphd::Service>(config);
      }
      owned->orphan_job_folders = liqsphd::check_database(owned->store, config.data_dir);
      if (owned->orphan_job_folders > 0)
        std::fprintf(stderr,
                     "liqsphd: warning: %zu job folder(s) under %s have no job in the database (an older backup "
                     "restored?); they are left as they are\n",
                     owned->orphan_job_folders, (config.data_dir / "jobs").c_str());
    } catch (const liqsphd::DbError& e) {
      throw liqsphd::StartupError(
          "cannot open the database " + (config.data_dir / "liqsphd.sqlite").string() + ": " + e.what() +
              (e.corrupt() ? " (it is damaged: restore it from a backup, or move it and jobs/ aside)" : ""),
          4);
    }
    auto& svc = *owned;
    // Crash recovery: whatever was running when the last process died goes back to the
    // queue, or fails as a poison job. On a full disk this may have to wait: the workers
    // retry it before they claim anything, and reads are served meanwhile.
    svc.executor->recover_interrupted();
    if (const auto why = svc.disk.refusal(); !why.empty()) std::fprintf(stderr, "liqsphd: %s\n", why.c_str());

    boost::asio::io_context ioc(svc.config.http_threads);
    liqsphd::HttpServer server(ioc, svc);
    const auto port = server.listen(svc.config.address, static_cast<unsigned short>(svc.config.port));
    if (!svc.config.port_file.empty()) write_port_file(svc.config.port_file, port);
    if (svc.config.executor == "slurm")
      std::fprintf(stderr, "liqsphd: listening on http://%s:%u (data %s; jobs go to Slurm: %d cpu(s) a run, folders in %s)\n",
                   svc.config.address.c_str(), port, svc.config.data_dir.c_str(), svc.config.slurm.cpus_per_run,
                   svc.executor->job_dir("").string().c_str());
    else
      std::fprintf(stderr, "liqsphd: listening on http://%s:%u (data %s, %d worker(s) x %d thread(s))\n",
                   svc.config.address.c_str(), port, svc.config.data_dir.c_str(), svc.config.workers,
                   svc.config.threads_per_worker);
    svc.executor->start();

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
        svc.executor->drain();
        ioc.stop();
      });
    });

    std::vector<std::thread> threads;
    for (int i = 1; i < svc.config.http_threads; ++i)
      threads.emplace_back([&] { serve(ioc, svc.config.db_patience_s); });
    serve(ioc, svc.config.db_patience_s);
    for (auto& t : threads) t.join();
    if (drainer.joinable()) drainer.join();
    std::fprintf(stderr, "liqsphd: stopped\n");
    return 0;
  } catch (const liqsphd::StartupError& e) {
    std::fprintf(stderr, "liqsphd: %s\n", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "liqsphd: %s\n", e.what());
    return 1;
  }
}
