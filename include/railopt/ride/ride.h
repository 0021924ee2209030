// railopt::ride: ride indices and comfort standards on one-sided spectra.
// Everything the vehicle model needs, in one include.
#pragma once

#include <railopt/ride/en12299.h>
#include <railopt/ride/iso2631.h>
#include <railopt/ride/spectrum.h>
#include <railopt/ride/sperling.h>
