// Model "pneumatic-sizing": the sizing and thermodynamics figures of sections 3.5,
// 4.4c-d, 4.5a and 5.5, computed from their equations.
#include <cmath>

#include "model_common.h"
#include <railopt/core/units.h>
#include <railopt/pneumatic/orifice_flow.h>
#include <railopt/pneumatic/pneumatic_models.h>
#include <railopt/pneumatic/sizing.h>

namespace railopt::pneumatic {
namespace {

using Spec = ParameterSpec;

// sizing.hydraulic_power_pressure: the pressure a unit of hydraulic flow is
// worth, the drop P_s - P_i of eq 5.5.5 or the absolute supply pressure.
enum class HydraulicPowerPressure { kDrop, kSupply };
constexpr EnumName<HydraulicPowerPressure> kHydraulicPowerPressureNames[] = {
    {HydraulicPowerPressure::kDrop, "drop"}, {HydraulicPowerPressure::kSupply, "supply"}};
constexpr std::span<const EnumName<HydraulicPowerPressure>> EnumNames(HydraulicPowerPressure) {
  return kHydraulicPowerPressureNames;
}

class SizingModel final : public Model {
 public:
  SizingModel() {
    ParameterSchema& s = schema_;
    internal::AddGasSchema(&s);
    s.Add(Spec::Real("gas.R_compressor", "in^2/s^2/degR", 2.48e5, "R",
                     "gas constant used for the compressor work in section 4.5a (2.48e5)")
              .Positive());
    internal::AddSupplySchema(&s);
    s.Add(Spec::Real("sizing.peak_force", "lbf", 3000.0, "F_max", "peak force per truck (4.2)")
              .Positive());
    s.Add(Spec::Real("sizing.pressure_fraction", "", 0.9, "",
                     "fraction of the supply-exhaust difference across the piston (eq 4.5.1)")
              .Range(0.01, 1.0));
    s.Add(
        Spec::Real("sizing.peak_stroke", "in", 1.5, "", "peak stroke (4.2, eq 4.5.5)").Positive());
    s.Add(Spec::Real("sizing.strokes", "", 3.0, "", "full strokes the accumulator covers (4.5a)")
              .Positive());
    s.Add(Spec::Real("sizing.chambers", "", 2.0, "",
                     "chambers filled per stroke (eq 4.5.5's 450 in^3 needs both airsprings)")
              .Positive());
    s.Add(Spec::Real("sizing.accumulator_drop", "psi", 10.0, "dP_acc",
                     "accepted accumulator pressure drop (4.5a)")
              .Positive());
    s.Add(Spec::Real("sizing.piston_area", "in^2", 25.0, "A_p",
                     "piston area used for the displaced volume (4.5a)")
              .Positive());
    s.Add(Spec::Real("sizing.flow_per_truck", "lbm/s", 0.115, "",
                     "average supply flow per truck (Table 4.5.4; from the airmass model)")
              .NonNegative());
    s.Add(Spec::Integer("vehicle.trucks_per_car", 2, "", "trucks per car").Range(1, 16));
    s.Add(Spec::Real("sizing.hydraulic.peak_force", "lbf", 1500.0, "", "section 3.5 peak force")
              .Positive());
    s.Add(Spec::Real("sizing.hydraulic.supply_pressure", "psi", 250.0, "",
                     "section 3.5 supply pressure")
              .Positive());
    s.Add(Spec::Real("sizing.hydraulic.peak_velocity", "in/s", 18.0, "",
                     "section 3.5 peak velocity (1.5 ft/s)")
              .Positive());
    s.Add(Spec::Real("sizing.hydraulic.time_constant", "s", 0.05, "tau",
                     "section 3.5 time constant (3 Hz)")
              .Positive());
    s.Add(Spec::Real("sizing.hydraulic.bulk_modulus", "psi", 60.0, "beta",
                     "section 3.5 bulk modulus (as printed, ~60 psi)")
              .Positive());
    s.Add(Spec::Choice("sizing.hydraulic_power_pressure", HydraulicPowerPressure::kDrop,
                       "hydraulic power per unit flow: P_s - P_i (eq 5.5.5) or P_s absolute"));
  }
  std::string_view name() const override { return "pneumatic-sizing"; }
  std::string_view description() const override {
    return "sizing and thermodynamics of the pneumatic system (3.5, 4.4, 4.5a, 5.5)";
  }
  const ParameterSchema& schema() const override { return schema_; }
  ThreadSafety thread_safety() const override { return ThreadSafety::kConstant; }
  std::vector<std::string> metric_names() const override {
    return {"nominal_pressure_ratio",
            "nominal_pressure_psia",
            "nominal_pressure_psig",
            "piston_area_in2",
            "displaced_volume_in3",
            "accumulator_volume_ft3",
            "specific_work_isothermal_hp_s_per_lbm",
            "specific_work_adiabatic_hp_s_per_lbm",
            "power_isothermal_hp_per_car",
            "power_adiabatic_hp_per_car",
            "flow_cfm_per_car",
            "power_coefficient_isothermal_psi",
            "power_coefficient_adiabatic_psi",
            "power_coefficient_hydraulic_psi",
            "hydraulic_power_ratio_isothermal",
            "hydraulic_power_ratio_adiabatic",
            "hydraulic_piston_area_in2",
            "hydraulic_cylinder_volume_in3",
            "hydraulic_peak_flow_in3_s",
            "valve_resistance_psi_s_per_in3"};
  }
  void Validate(const ParameterSet& p) const override {
    if (!(p.Real("supply.pressure") > p.Real("supply.exhaust_pressure"))) {
      throw UserError(p.Source("supply.pressure"), "supply.pressure",
                      "must exceed supply.exhaust_pressure");
    }
  }
  Evaluation Evaluate(const ParameterSet& p, const EvaluationOptions&) const override {
    const GasProperties gas = internal::ReadGas(p);
    const SupplyConditions sup = internal::ReadSupply(p);
    const OrificeFlow flow(gas);
    Evaluation e;
    Metrics& m = e.metrics;
    const double ps = sup.supply_pressure, pe = sup.exhaust_pressure;
    const double pv = NominalChamberPressure(flow, ps, pe);  // eqs 4.5.2-4.5.4
    m.Add("nominal_pressure_ratio", pv / ps);
    m.Add("nominal_pressure_psia", pv);
    m.Add("nominal_pressure_psig", pv - pe);
    m.Add("piston_area_in2",
          PistonArea(p.Internal("sizing.peak_force"), p.Real("sizing.pressure_fraction"), ps - pe));
    const double dv =
        DisplacedVolume(p.Real("sizing.strokes"), p.Real("sizing.chambers"),
                        p.Internal("sizing.piston_area"), p.Internal("sizing.peak_stroke"));
    m.Add("displaced_volume_in3", dv);
    m.Add("accumulator_volume_ft3",
          AccumulatorVolume(pv, p.Internal("sizing.accumulator_drop"), dv) / 1728.0);
    const double rc = p.Internal("gas.R_compressor");
    const double w_iso = SpecificWorkIsothermal(rc, sup.temperature, pe, ps);
    const double w_adi = SpecificWorkAdiabatic(gas.k, rc, sup.temperature, pe, ps);
    m.Add("specific_work_isothermal_hp_s_per_lbm", SpecificWorkHpSecPerLbm(w_iso));
    m.Add("specific_work_adiabatic_hp_s_per_lbm", SpecificWorkHpSecPerLbm(w_adi));
    const double trucks = static_cast<double>(p.Integer("vehicle.trucks_per_car"));
    const double flow_lbm = units::FromInternal(p.Internal("sizing.flow_per_truck"), "lbm/s");
    m.Add("power_isothermal_hp_per_car", trucks * CompressorPowerHp(flow_lbm, w_iso));
    m.Add("power_adiabatic_hp_per_car", trucks * CompressorPowerHp(flow_lbm, w_adi));
    m.Add("flow_cfm_per_car", trucks * FreeAirFlowCfm(flow_lbm, gas.R, sup.temperature, pe));
    AddPowerCoefficients(p, gas.k, pv, pe, ps, &m);
    // Section 3.5.
    const double area =
        p.Internal("sizing.hydraulic.peak_force") / p.Internal("sizing.hydraulic.supply_pressure");
    const double volume = area * 2.0 * p.Internal("sizing.peak_stroke");
    m.Add("hydraulic_piston_area_in2", area);
    m.Add("hydraulic_cylinder_volume_in3", volume);
    m.Add("hydraulic_peak_flow_in3_s", area * p.Internal("sizing.hydraulic.peak_velocity"));
    m.Add("valve_resistance_psi_s_per_in3",
          ValveResistance(p.Internal("sizing.hydraulic.time_constant"), volume,
                          p.Internal("sizing.hydraulic.bulk_modulus")));
    return e;
  }
  std::unique_ptr<Model> Clone() const override { return std::make_unique<SizingModel>(); }

 private:
  // Eqs 5.5.5-5.5.6 with P_n = nominal chamber pressure, T_n = T_i, and the ratios
  // of the pneumatic to the hydraulic coefficient (section 5.5's "1.85 to 2.61").
  static void AddPowerCoefficients(const ParameterSet& p, double k, double pv, double pe, double ps,
                                   Metrics* m) {
    const double iso = PowerCoefficientIsothermal(pv, pe, ps);
    const double adi = PowerCoefficientAdiabatic(k, pv, pe, ps);
    const double hyd = p.Choice<HydraulicPowerPressure>("sizing.hydraulic_power_pressure") ==
                               HydraulicPowerPressure::kSupply
                           ? ps
                           : ps - pe;
    m->Add("power_coefficient_isothermal_psi", iso);
    m->Add("power_coefficient_adiabatic_psi", adi);
    m->Add("power_coefficient_hydraulic_psi", hyd);
    m->Add("hydraulic_power_ratio_isothermal", iso / hyd);
    m->Add("hydraulic_power_ratio_adiabatic", adi / hyd);
  }

  ParameterSchema schema_;
};

}  // namespace

std::unique_ptr<Model> MakeSizingModel() { return std::make_unique<SizingModel>(); }

}  // namespace railopt::pneumatic
