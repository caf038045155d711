#pragma once
// liqsph plot RESULTS.h5 [--out DIR] [--only NAME]
// The engineering views of a run (api/result_plots.hpp) as SVG files in DIR (default: a
// plots/ folder beside the result file): each line probe's quantities along the line at
// six times (for a lateral-spreading case the ground-surface displacement along the slope,
// and the displacement profile against height at a section), each other probe's history.
namespace liqsph::cli {

int run_plot_command(int argc, char** argv);

}  // namespace liqsph::cli
