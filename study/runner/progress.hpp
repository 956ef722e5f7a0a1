// Progress of a running study. On a terminal, one live line redrawn twice a second:
//   "  12/24 done   2 running   1 failed   elapsed 0:42   ETA 0:40"
// Elsewhere (a log, a pipe), one line per finished case. Thread-safe.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include "study/store/case_record.hpp"

namespace tkasim::study {

enum class ProgressMode {
  Auto,  // Live on a terminal, Lines otherwise
  Live,
  Lines,
  Silent,
};

class ProgressReporter {
 public:
  // total: the number of cases to run; out: where to write (stderr by default).
  ProgressReporter(std::size_t total, ProgressMode mode, std::FILE* out = stderr);
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;
  ~ProgressReporter();  // stop()

  void caseStarted();
  void caseFinished(const std::string& id, const std::string& label, CaseStatus status,
                    double wall_time_s);
  // Stops the live line (leaving its last state on screen). Idempotent.
  void stop();

 private:
  std::string formatLine() const;
  void draw();

  std::size_t total_;
  ProgressMode mode_;
  std::FILE* out_;
  std::chrono::steady_clock::time_point start_;
  std::atomic<std::size_t> done_{0}, running_{0}, failed_{0};
  std::mutex mutex_;  // output, stopping_
  std::condition_variable wake_;
  bool stopping_ = false;
  std::thread ticker_;
};

// "1:05", "1:02:03", or "--" for a negative time.
std::string formatDuration(double seconds);

}  // namespace tkasim::study
