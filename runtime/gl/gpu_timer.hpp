#pragma once
#include <glad/gl.h>

namespace gridshadow {

/// GPU time of the GL commands between begin() and end(), via a GL_TIME_ELAPSED query (core
/// since 3.3). Only one GL_TIME_ELAPSED query may be active at a time, so timers do not nest.
/// Move-only; requires a current context.
///
/// Call begin() before the first command of the work, clears included: llvmpipe restarts the
/// query on every tile of a scene that already holds commands, so the result then covers only
/// each thread's last tile (a pass of two draws after a stencil clear reads a small fraction of
/// its wall time). A frame timed from its first command reads a little under the wall clock (the
/// G-buffer pass's binning); a lone pass with a trivial shader can still read near 0, which is
/// why the segment tracer times with the wall clock.
class GpuTimer {
public:
    GpuTimer();
    GpuTimer(GpuTimer&& other) noexcept;
    GpuTimer& operator=(GpuTimer&& other) noexcept;
    GpuTimer(const GpuTimer&) = delete;
    GpuTimer& operator=(const GpuTimer&) = delete;
    ~GpuTimer();

    /// Starts timing. Throws std::logic_error if this timer is already running.
    void begin();
    /// Stops timing. Throws std::logic_error if begin() was not called.
    void end();
    /// Whether the result of the last begin()/end() pair is ready without waiting.
    [[nodiscard]] bool ready() const;
    /// Milliseconds of GPU time between the last begin() and end(); waits for the GPU to get
    /// there. Throws std::logic_error if no begin()/end() pair has completed.
    [[nodiscard]] double elapsed_ms() const;

private:
    GLuint query_ = 0;
    bool running_ = false;
    bool measured_ = false;
};

}  // namespace gridshadow
