#include "gpu_timer.hpp"

#include <stdexcept>
#include <utility>

namespace gridshadow {

GpuTimer::GpuTimer() { glGenQueries(1, &query_); }

GpuTimer::GpuTimer(GpuTimer&& other) noexcept
    : query_(std::exchange(other.query_, 0)),
      running_(std::exchange(other.running_, false)),
      measured_(std::exchange(other.measured_, false)) {}

GpuTimer& GpuTimer::operator=(GpuTimer&& other) noexcept {
    if (this != &other) {
        if (query_ != 0) glDeleteQueries(1, &query_);
        query_ = std::exchange(other.query_, 0);
        running_ = std::exchange(other.running_, false);
        measured_ = std::exchange(other.measured_, false);
    }
    return *this;
}

GpuTimer::~GpuTimer() {
    if (query_ == 0) return;
    if (running_) glEndQuery(GL_TIME_ELAPSED);
    glDeleteQueries(1, &query_);
}

void GpuTimer::begin() {
    if (running_) throw std::logic_error("GpuTimer::begin: already running");
    glBeginQuery(GL_TIME_ELAPSED, query_);
    running_ = true;
}

void GpuTimer::end() {
    if (!running_) throw std::logic_error("GpuTimer::end: begin() was not called");
    glEndQuery(GL_TIME_ELAPSED);
    running_ = false;
    measured_ = true;
}

bool GpuTimer::ready() const {
    if (!measured_) return false;
    GLint available = GL_FALSE;
    glGetQueryObjectiv(query_, GL_QUERY_RESULT_AVAILABLE, &available);
    return available == GL_TRUE;
}

double GpuTimer::elapsed_ms() const {
    if (!measured_) throw std::logic_error("GpuTimer::elapsed_ms: no completed measurement");
    GLuint64 nanoseconds = 0;
    glGetQueryObjectui64v(query_, GL_QUERY_RESULT, &nanoseconds);
    return static_cast<double>(nanoseconds) * 1e-6;
}

}  // namespace gridshadow
