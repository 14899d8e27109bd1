#pragma once
// A progress bar on stderr for runs longer than about a second.
#include <chrono>

#include "dedstream/engines/engine.hpp"

namespace dedstream::app {

class ProgressBar final : public engines::ProgressSink {
public:
    explicit ProgressBar(bool enabled);
    ~ProgressBar() override;
    void update(double fraction, double simulated_s) override;

private:
    bool enabled_;
    bool tty_;
    bool shown_ = false;
    std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace dedstream::app
