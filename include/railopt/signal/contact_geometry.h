// Wheel and rail profile shapes to the contact table of signal/profile.h:
// rolling radii and contact angles against the wheelset's lateral shift, which
// eq 2.3.1 and eq 2.3.2 then linearize (the thesis' Figures 2.3.1-2.3.2 came from
// such a computation on measured profiles).
//
// Shapes (one side; the other side is their mirror image, a symmetric wheelset
// on symmetric track), lateral coordinate s in in, positive outward (away from
// the track centre, the sense of a positive shift toward that rail):
//   wheel: rolling radius r_w(s) at lateral position s of the wheel, s = 0 at the
//          nominal running line (a tread of conicity l: r_w = r_0 - l s);
//   rail:  head height z_r(s) (upward) at lateral position s of the track.
// CSV headers `lateral_in,radius_in` and `lateral_in,height_in` (any length unit),
// lateral strictly increasing.
//
// Contact (a rigid wheel on a rigid rail, the wheelset's roll neglected as in
// the thesis' linear analysis): with the wheelset shifted by y toward a rail,
// the wheel descends until it first touches, at the rail point s* maximizing
// r_w(s - y) + z_r(s) over the rail's samples where both shapes are defined;
// the rolling radius is r_w(s* - y) and the contact angle atan(z_r'(s*)) (the
// rail's slope there, positive toward the flange). The other wheel sees -y.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <railopt/signal/profile.h>

namespace railopt::signal {

struct ProfileShape {
  std::string source;
  std::vector<double> lateral_in;  // strictly increasing
  std::vector<double> value_in;    // rolling radius (wheel) or head height (rail), in
};

// Throws CsvError naming file, line and column: the first column not a lateral
// length `lateral_<unit>`, the second not `radius_<unit>` (wheel) or
// `height_<unit>` (rail), lateral not increasing, fewer than 3 points.
ProfileShape ParseWheelShapeCsv(std::string_view text, const std::string& file);
ProfileShape ParseRailShapeCsv(std::string_view text, const std::string& file);
ProfileShape ReadWheelShapeCsv(const std::string& path);
ProfileShape ReadRailShapeCsv(const std::string& path);

// The contact table at shifts -max_shift_in .. +max_shift_in in steps of
// step_in (both > 0): rolling radius difference r_L - r_R and contact angle
// difference delta_L - delta_R. Throws UserError naming the wheel's file when a
// shift leaves no overlap of the two shapes.
WheelRailProfile ContactTable(const ProfileShape& wheel, const ProfileShape& rail,
                              double max_shift_in, double step_in);

}  // namespace railopt::signal
