// Fuzz target: a time-history CSV (signal::ParseTimeHistoryCsv).
#include "harness.h"
#include <railopt/signal/time_history.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  railopt::fuzz::AcceptUserErrors([&] {
    (void)railopt::signal::ParseTimeHistoryCsv(railopt::fuzz::Text(data, size), "<fuzz>");
  });
  return 0;
}
