// A test hook for fault injection (tests/service/fault_injection_test.cc): with the environment
// variable ADCC_TEST_FAULTS="point:N,point:N" set, the Nth pass (1-based) through each named
// point throws FaultInjected, as a failing allocation or a failing DDS call would. Unset (the
// normal case) it costs a flag test; the variable is read once, at the first pass. The points: result_write (the daemon's result
// writer, before a dds_write), upload_hash (the compile thread, outside the compile's own
// error handling), final_build (building a final message on a worker), client_receive (the
// client's receive thread, handling a result).
#pragma once

#include <stdexcept>

namespace adcc::wire {

class FaultInjected : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws FaultInjected when `point` is armed for this pass.
void FaultPoint(const char* point);
/// Whether ADCC_TEST_FAULTS is set (the daemon logs it at start).
bool FaultsArmed();

}  // namespace adcc::wire
