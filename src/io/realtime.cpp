// SPDX-License-Identifier: Apache-2.0
#include "io/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace hfpc::io {

RealtimeSetup enter_realtime(int priority) {
  RealtimeSetup setup;
  sched_param param{};
  param.sched_priority = priority;
  const int sched_error = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  setup.fifo = sched_error == 0;
  setup.locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  const int lock_errno = errno;
  setup.message = setup.fifo ? "SCHED_FIFO priority " + std::to_string(priority)
                             : std::string("SCHED_FIFO not permitted (") + std::strerror(sched_error) +
                                   "; needs CAP_SYS_NICE or an rtprio limit): normal scheduling";
  setup.message += setup.locked ? ", memory locked"
                                : std::string(", mlockall not permitted (") + std::strerror(lock_errno) +
                                      "; needs CAP_IPC_LOCK or a memlock limit): memory may page";
  return setup;
}

void leave_realtime(const RealtimeSetup& setup) noexcept {
  if (setup.fifo) {
    sched_param param{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  }
  if (setup.locked) munlockall();
}

}  // namespace hfpc::io
