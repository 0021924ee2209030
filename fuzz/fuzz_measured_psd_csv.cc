// Fuzz target: a measured PSD CSV (signal::ParseMeasuredPsdCsv), read as an
// identify study reads it both ways: the averages from the file, and from the
// study with unitless columns allowed.
#include "harness.h"
#include <railopt/signal/measured_psd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  namespace signal = railopt::signal;
  const std::string_view text = railopt::fuzz::Text(data, size);
  railopt::fuzz::AcceptUserErrors([&] { (void)signal::ParseMeasuredPsdCsv(text, "<fuzz>"); });
  railopt::fuzz::AcceptUserErrors([&] {
    signal::MeasuredPsdReadOptions options;
    options.averages = 20.0;
    options.allow_unitless = true;
    (void)signal::ParseMeasuredPsdCsv(text, "<fuzz>", options);
  });
  return 0;
}
