#include "progress_bar.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace dedstream::app {

ProgressBar::ProgressBar(bool enabled)
    : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0), start_(std::chrono::steady_clock::now()), last_(start_) {}

ProgressBar::~ProgressBar() {
    if (shown_ && tty_) std::fputc('\n', stderr);
}

void ProgressBar::update(double fraction, double simulated_s) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double since = std::chrono::duration<double>(now - last_).count();
    // Quiet for the first second; then ~5 updates a second on a terminal, one
    // line every 10 s into a log file.
    if (elapsed < 1.0 || since < (tty_ ? 0.2 : 10.0)) {
        if (!(fraction >= 1.0 && shown_)) return;
    }
    last_ = now;
    shown_ = true;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width + 0.5);
    const double eta = fraction > 0.01 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                            std::string(static_cast<std::size_t>(width - filled), '.');
    std::fprintf(stderr, "%s[%s] %5.1f%%  t_sim %.3f ms  wall %.1f s  eta %.0f s%s", tty_ ? "\r" : "", bar.c_str(),
                 100.0 * fraction, simulated_s * 1e3, elapsed, eta, tty_ ? "" : "\n");
    std::fflush(stderr);
}

}  // namespace dedstream::app
