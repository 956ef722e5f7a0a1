#include "study/runner/interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>

namespace tkasim::study {
namespace {

std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);  // safe to set in a signal handler

void onInterrupt(int) {
  g_interrupted.store(true);
  signal(SIGINT, SIG_DFL);  // a second Ctrl-C stops at once
  constexpr char kMessage[] =
      "\ntkasim: interrupted: no new cases start; the running ones finish and are stored "
      "(Ctrl-C again to stop at once)\n";
  const ssize_t ignored = write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  (void)ignored;
}

}  // namespace

void installInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

bool interruptRequested() {
  return g_interrupted.load();
}

void clearInterruptRequest() {
  g_interrupted.store(false);
  installInterruptHandler();
}

}  // namespace tkasim::study
