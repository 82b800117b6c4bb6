#pragma once
// tandem-rt exit codes (docs/rt.md). Scripts and tests rely on them.
namespace tandem::apps::rt_exit {

inline constexpr int kOk = 0;
inline constexpr int kError = 1;          ///< unexpected exception
inline constexpr int kUsage = 2;          ///< bad command line
inline constexpr int kConfig = 3;         ///< vehicle file rejected
inline constexpr int kRights = 4;         ///< RT rights missing under rights = "enforce"
inline constexpr int kShm = 5;            ///< shared memory in use / cannot be created
inline constexpr int kCheckRtFailed = 6;  ///< --check-rt saw allocations or locks after start
inline constexpr int kFault = 7;          ///< the loop stopped on a fault (safe state reached)
inline constexpr int kIo = 8;             ///< a bus could not be opened, or the vehicle file lacks a drive

}  // namespace tandem::apps::rt_exit
