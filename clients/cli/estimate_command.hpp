#pragma once
// liqsph estimate CASE.json [--threads N] [--json] [--server URL [--token T]]
// What a case will cost, without running it (issue 10 §4): particles, the time step and
// what bounds it, the steps, the particle state's memory and the predicted wall time with
// its range. Here the wall time comes from the built-in rate (this machine has no history of
// finished runs to calibrate on); with --server the daemon answers (POST /estimate) from the
// jobs it has finished.
namespace liqsph::cli {

int run_estimate_command(int argc, char** argv);

}  // namespace liqsph::cli
