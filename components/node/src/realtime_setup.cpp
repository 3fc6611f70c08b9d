#include "cdik/node/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace cdik::node {

void lockMemoryIfConfigured(const NodeConfig::Loop& loop) {
  if (!loop.mlockall) return;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int error = errno;
    throw std::runtime_error(std::string("loop.mlockall: mlockall failed: ") + std::strerror(error) +
                             " (needs CAP_IPC_LOCK or a large enough 'ulimit -l'; or set loop.mlockall: false)");
  }
}

void applyLoopThreadPolicy(std::thread& thread, const NodeConfig::Loop& loop) {
  if (loop.cpu >= 0) {
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    CPU_SET(loop.cpu, &cpus);
    const int error = pthread_setaffinity_np(thread.native_handle(), sizeof(cpus), &cpus);
    if (error != 0) {
      throw std::runtime_error("loop.cpu: cannot pin the loop thread to CPU " + std::to_string(loop.cpu) + ": " +
                               std::strerror(error));
    }
  }
  if (loop.sched_fifo) {
    sched_param parameters{};
    parameters.sched_priority = loop.sched_priority;
    const int error = pthread_setschedparam(thread.native_handle(), SCHED_FIFO, &parameters);
    if (error != 0) {
      throw std::runtime_error("loop.sched_fifo: cannot make the loop thread SCHED_FIFO at priority " +
                               std::to_string(loop.sched_priority) + ": " + std::strerror(error) +
                               " (needs CAP_SYS_NICE or an 'rtprio' limit; or set loop.sched_fifo: false)");
    }
  }
}

ScopedDdsThreadPolicy::ScopedDdsThreadPolicy(const NodeConfig::Loop& loop) {
  if (loop.dds_priority <= 0) return;
  pthread_getschedparam(pthread_self(), &old_policy_, &old_parameters_);
  sched_param parameters{};
  parameters.sched_priority = loop.dds_priority;
  const int error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &parameters);
  if (error != 0) {
    throw std::runtime_error("loop.dds_priority: cannot create Fast DDS's threads SCHED_FIFO at priority " +
                             std::to_string(loop.dds_priority) + ": " + std::strerror(error) +
                             " (needs CAP_SYS_NICE or an 'rtprio' limit; or set loop.dds_priority: 0)");
  }
  changed_ = true;
}

ScopedDdsThreadPolicy::~ScopedDdsThreadPolicy() {
  if (changed_) pthread_setschedparam(pthread_self(), old_policy_, &old_parameters_);
}

void prefaultStack(std::size_t bytes) noexcept {
  constexpr std::size_t kMax = 256 * 1024;
  unsigned char buffer[kMax];
  std::memset(buffer, 0, bytes < kMax ? bytes : kMax);
  asm volatile("" : : "r"(buffer) : "memory");  // keep the writes: the point is touching the pages
}

}  // namespace cdik::node
