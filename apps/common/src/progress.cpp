#include "apps/progress.hpp"

#include <algorithm>
#include <cstdio>

#include <unistd.h>

namespace apps {

ProgressBar::ProgressBar(std::string label, bool quiet)
    : m_label(std::move(label)), m_enabled(!quiet && ::isatty(STDERR_FILENO) == 1),
      m_start(std::chrono::steady_clock::now()), m_last(m_start - std::chrono::seconds(1)) {}

ProgressBar::~ProgressBar() { finish(); }

bool ProgressBar::update(double fraction) {
  if (!m_enabled) return true;
  std::lock_guard lock(m_mutex);
  if (m_finished) return true;
  const auto now = std::chrono::steady_clock::now();
  if (now - m_last < std::chrono::milliseconds(100) && fraction < 1.0) return true;
  m_last = now;
  const double f = std::clamp(fraction, 0.0, 1.0);
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(f * kWidth);
  const double elapsed = std::chrono::duration<double>(now - m_start).count();
  // Remaining time, linear in the fraction done (shown once 2 % are done and 2 s have passed).
  char eta[32] = "";
  if (f >= 0.02 && f < 1.0 && elapsed >= 2.0) std::snprintf(eta, sizeof eta, ", ~%.0fs left", elapsed * (1.0 - f) / f);
  std::fprintf(stderr, "\r%s [%.*s%*s] %5.1f%% %6.1fs%-18s", m_label.c_str(), filled, "##############################",
               kWidth - filled, "", 100.0 * f, elapsed, eta);
  std::fflush(stderr);
  return true;
}

void ProgressBar::finish() {
  if (!m_enabled) return;
  std::lock_guard lock(m_mutex);
  if (m_finished) return;
  m_finished = true;
  std::fputc('\n', stderr);
}

}  // namespace apps
