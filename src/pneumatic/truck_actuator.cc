#include <railopt/pneumatic/truck_actuator.h>

#include <variant>

#include "actuator_checks.h"
#include "force_loop.h"
#include <railopt/core/error.h>

namespace railopt::pneumatic {

bool TruckActuatorOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  if (!(initial_pressure > 0.0)) return fail("initial pressure must be > 0");
  if (valve.kind == ValveKind::kBangBang && valve.bandwidth_hz > 0.0)
    return fail("valve.bandwidth_hz applies only to a spool valve");
  return internal::ValidActuatorParts(*this, error);
}

// The force loop with or without the spool's state (P_a, P_b at 0 and 1, s at 2).
struct TruckActuator::Loop {
  std::variant<internal::ForceLoop<0, false>, internal::ForceLoop<0, true>> loop;
};

namespace {

std::variant<internal::ForceLoop<0, false>, internal::ForceLoop<0, true>> MakeLoop(
    const TruckActuatorOptions& o) {
  if (o.valve.SpoolLagged()) return internal::ForceLoop<0, true>(o);
  return internal::ForceLoop<0, false>(o);
}

}  // namespace

TruckActuator::TruckActuator(const TruckActuatorOptions& options) : options_(options) {
  std::string why;
  RAILOPT_CHECK(options.IsValid(&why), why);
  num_states_ = options.valve.SpoolLagged() ? 3 : 2;
  loop_ = std::make_unique<Loop>(Loop{MakeLoop(options_)});
}

TruckActuator::~TruckActuator() = default;
TruckActuator::TruckActuator(TruckActuator&&) noexcept = default;
TruckActuator& TruckActuator::operator=(TruckActuator&&) noexcept = default;

TruckActuator::State TruckActuator::InitialState() const {
  return {options_.initial_pressure, options_.initial_pressure, 0.0};
}

double TruckActuator::Force(double stroke, const State& x) const {
  return std::visit(
      [&](const auto& loop) { return Actuator::Force(loop.actuator().At(stroke), x[0], x[1]); },
      loop_->loop);
}

double TruckActuator::StrokeLimit() const {
  return std::visit([](const auto& loop) { return loop.actuator().StrokeLimit(); }, loop_->loop);
}

TruckActuatorSample TruckActuator::Rates(double t, double stroke, double stroke_rate,
                                         double desired, bool update_valve, const State& x,
                                         State* rates) {
  const double n = options_.polytropic_n;
  return std::visit(
      [&](auto& loop) {
        const ActuatorState geo = loop.actuator().At(stroke);
        TruckActuatorSample sample;
        sample.force = Actuator::Force(geo, x[0], x[1]);
        double command = 0.0;
        const ValveFlows flows = loop.Flows(t, x, desired, sample.force, update_valve, &command);
        // eq 4.4.8 for both chambers: V_a = V_0 + A_vo y grows with the stroke, V_b shrinks.
        const double volume_rate = loop.actuator().avo() * stroke_rate;
        (*rates)[0] =
            ChamberPressureRate(n, loop.head(), x[0], geo.volume_a, flows.w_a, volume_rate);
        (*rates)[1] =
            ChamberPressureRate(n, loop.head(), x[1], geo.volume_b, flows.w_b, -volume_rate);
        (*rates)[2] = 0.0;
        if constexpr (std::is_same_v<std::decay_t<decltype(loop)>, internal::ForceLoop<0, true>>)
          (*rates)[2] = loop.SpoolRate(command, x);
        sample.area = flows.area;
        sample.supply_flow = flows.supply;
        sample.command = command;
        sample.flow_a = flows.w_a;
        sample.flow_b = flows.w_b;
        return sample;
      },
      loop_->loop);
}

}  // namespace railopt::pneumatic
