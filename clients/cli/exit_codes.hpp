#pragma once
// Exit codes of every liqsph subcommand, local and remote (README, "Running a case").
namespace liqsph::cli {
inline constexpr int kExitOk = 0, kExitUsage = 1, kExitBadCase = 2, kExitUnstable = 3, kExitCancelled = 4,
                     kExitSuspended = 5;
}  // namespace liqsph::cli
