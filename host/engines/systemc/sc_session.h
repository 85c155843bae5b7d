// SPDX-License-Identifier: MIT
// Internal to the systemc engine (systemc_engine.cc owns the one SystemC
// hierarchy of the process): what its other renderers share with it.
#ifndef VRC_HOST_ENGINES_SYSTEMC_SC_SESSION_H_
#define VRC_HOST_ENGINES_SYSTEMC_SC_SESSION_H_

#include <mutex>

#include <tlm>

#include "sim/systemc/sc_board.h"

namespace vrc::host {

// Held by every render of the process's one kernel (renders take turns).
std::mutex& SystemcKernelMutex();

// The process's ray-casting board of width `bits` and the host's initiator
// socket bound to it; both null when none is built. Elaborates the
// hierarchy on first use.
struct ScRcBoard {
  sim::ScBoard* board = nullptr;
  tlm::tlm_initiator_socket<>* socket = nullptr;
};
ScRcBoard ScRaycastBoard(int bits);

}  // namespace vrc::host

#endif  // VRC_HOST_ENGINES_SYSTEMC_SC_SESSION_H_
