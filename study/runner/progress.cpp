#include "study/runner/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace tkasim::study {

std::string formatDuration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "--";
  const long total = std::lround(seconds);
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60,
                  total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld", total / 60, total % 60);
  }
  return buffer;
}

ProgressReporter::ProgressReporter(std::size_t total, ProgressMode mode, std::FILE* out)
    : total_(total), mode_(mode), out_(out), start_(std::chrono::steady_clock::now()) {
  if (mode_ == ProgressMode::Auto) {
    mode_ = isatty(fileno(out_)) ? ProgressMode::Live : ProgressMode::Lines;
  }
  if (mode_ == ProgressMode::Live && total_ > 0) {
    ticker_ = std::thread([this] {
      std::unique_lock lock(mutex_);
      while (!stopping_) {
        std::fprintf(out_, "\r%s\x1b[K", formatLine().c_str());
        std::fflush(out_);
        wake_.wait_for(lock, std::chrono::milliseconds(500));
      }
    });
  }
}

ProgressReporter::~ProgressReporter() {
  stop();
}

std::string ProgressReporter::formatLine() const {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t done = done_;
  const double eta =
      done == 0 ? -1.0 : elapsed / static_cast<double>(done) * static_cast<double>(total_ - done);
  char buffer[160];
  std::snprintf(buffer, sizeof buffer,
                "  %zu/%zu done   %zu running   %zu failed   elapsed %s   ETA %s", done, total_,
                running_.load(), failed_.load(), formatDuration(elapsed).c_str(),
                done == total_ ? "0:00" : formatDuration(eta).c_str());
  return buffer;
}

void ProgressReporter::caseStarted() {
  ++running_;
}

void ProgressReporter::caseFinished(const std::string& id, const std::string& label,
                                    CaseStatus status, double wall_time_s) {
  --running_;
  ++done_;
  if (status != CaseStatus::Completed) ++failed_;
  if (mode_ == ProgressMode::Lines) {
    std::lock_guard lock(mutex_);
    std::fprintf(out_, "[%zu/%zu] %s (%s): %s in %.2f s\n", done_.load(), total_, id.c_str(),
                 label.c_str(), std::string(toString(status)).c_str(), wall_time_s);
    std::fflush(out_);
  }
}

void ProgressReporter::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake_.notify_one();
  if (ticker_.joinable()) {
    ticker_.join();
    std::fprintf(out_, "\r%s\x1b[K\n", formatLine().c_str());
    std::fflush(out_);
  }
}

}  // namespace tkasim::study
