// Fuzz target: a measured track PSD table (track::TabulatedSpatialPsd::ParseCsv),
// and the interpolation over the table it returns.
#include "harness.h"
#include <railopt/track/track_psd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  railopt::fuzz::AcceptUserErrors([&] {
    const auto table =
        railopt::track::TabulatedSpatialPsd::ParseCsv(railopt::fuzz::Text(data, size), "<fuzz>");
    (void)table.Alignment(table.omega().front());
    (void)table.Crosslevel(table.omega().back());
  });
  return 0;
}
