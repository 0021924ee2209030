// Direct reproduction of the thesis' pneumatic figures (chapters 4-5) with the
// sampled RK4 of DYSYS at a 0.5 ms step. Every row: thesis value, tolerance and the
// reason for it. Rows the thesis contradicts itself on are in docs/pneumatic.md and
// studies/pneumatic-reproduction.toml (reproduced = false), not asserted here.
#include <cmath>
#include <map>
#include <string>
#include <variant>

#include <gtest/gtest.h>

#include <railopt/model/model_registry.h>
#include <railopt/pneumatic/pneumatic_models.h>

namespace railopt::pneumatic {
namespace {

using Settings = std::map<std::string, ParameterValue>;

Metrics RunModel(const std::string& model_name, const Settings& settings) {
  const auto model = MakeModel(model_name);
  ParameterSet p(&model->schema());
  if (model->schema().Find("sim.integrator") != nullptr) {
    p.Set("sim.integrator", std::string("dysys-rk4"), SourceLocation{});
    p.Set("sim.dt", 0.0005, SourceLocation{});
  }
  for (const auto& [key, value] : settings) p.Set(key, value, SourceLocation{});
  model->Validate(p);
  const Evaluation e = model->Evaluate(p, EvaluationOptions());
  EXPECT_TRUE(e.ok()) << e.reason;
  return e.metrics;
}

struct Row {
  std::string metric;
  double thesis;
  double tolerance_pct;
};

void Expect(const Metrics& m, const std::vector<Row>& rows, const std::string& where) {
  for (const Row& row : rows) {
    const double* value = m.Find(row.metric);
    ASSERT_NE(value, nullptr) << row.metric;
    EXPECT_NEAR(*value, row.thesis, std::abs(row.thesis) * row.tolerance_pct / 100.0)
        << where << ": " << row.metric;
  }
}

// Tolerance 2 %: the thesis prints 3 significant digits, and its single-precision
// FORTRAN ran at a DYSYS step it does not print (a stated modelling difference; our
// sampled RK4 moves less than 0.3 % from 0.5 to 0.25 ms). Flow rows 2.5 %: the flow
// scales as 1/R, whose printed values differ (2.4e5 / 2.47e5 / 2.48e5).
TEST(ReproductionTest, Table454PassiveAndIdeal) {
  Expect(
      RunModel("airmass", {{"actuator.mode", std::string("passive")}}),
      {{"rms_displacement_in", 0.601, 2}, {"rms_stroke_in", 0.539, 2}, {"rms_accel_g", 0.0478, 2}},
      "passive");
  Expect(RunModel("airmass", {{"actuator.mode", std::string("ideal")}}),
         {{"rms_displacement_in", 0.318, 2},
          {"rms_stroke_in", 0.479, 2},
          {"rms_force_lb", 914, 2},
          {"rms_accel_g", 0.0281, 2}},
         "ideal");
}

TEST(ReproductionTest, Table454Pneumatic) {
  struct Column {
    double kf;
    std::vector<Row> rows;
  };
  // Peak A_eff of the kf = 0.0003 column (printed .114) is left out: the text gives
  // "about 0.14" twice (4.5c, 5.2) and Table 5.2.1 "0.14"; it is checked below.
  const std::vector<Column> columns = {
      {0.00008,
       {{"rms_displacement_in", 0.3317, 2},
        {"rms_stroke_in", 0.454, 2},
        {"rms_force_lb", 899, 2},
        {"rms_aeff_in2", 0.0539, 2},
        {"peak_aeff_in2", 0.113, 2},
        {"avg_flow_lbm_s", 0.112, 2.5},
        {"avg_flow_cfm_per_car", 180, 2.5},
        {"rms_accel_g", 0.0390, 2}}},
      {0.0003,
       {{"rms_displacement_in", 0.323, 2},
        {"rms_stroke_in", 0.470, 2},
        {"rms_force_lb", 899, 2},
        {"rms_aeff_in2", 0.0587, 2},
        {"avg_flow_lbm_s", 0.115, 2.5},
        {"avg_flow_cfm_per_car", 185, 2.5},
        {"rms_accel_g", 0.0307, 2}}},
      {0.0008,
       {{"rms_displacement_in", 0.319, 2},
        {"rms_stroke_in", 0.475, 2},
        {"rms_force_lb", 907, 2},
        {"rms_aeff_in2", 0.0601, 2},
        {"peak_aeff_in2", 0.150, 2},
        {"avg_flow_lbm_s", 0.114, 2.5},
        {"avg_flow_cfm_per_car", 183, 2.5},
        {"rms_accel_g", 0.0289, 2}}},
      {0.003,
       {{"rms_displacement_in", 0.319, 2},
        {"rms_stroke_in", 0.476, 2},
        {"rms_force_lb", 913, 2},
        {"rms_aeff_in2", 0.0617, 2},
        {"peak_aeff_in2", 0.162, 2},
        {"avg_flow_lbm_s", 0.113, 2.5},
        {"avg_flow_cfm_per_car", 181, 2.5},
        {"rms_accel_g", 0.0280, 2}}},
  };
  for (const Column& c : columns) {
    Expect(RunModel("airmass", {{"actuator.kf", c.kf}}), c.rows, "kf=" + std::to_string(c.kf));
  }
  Expect(RunModel("airmass", {{"actuator.kf", 0.0003}}), {{"peak_aeff_in2", 0.14, 2}},
         "text 4.5c: peak orifice about 0.14");
}

TEST(ReproductionTest, Table521ValveSaturation) {
  const std::vector<std::pair<double, std::vector<Row>>> rows = {
      {0.14,
       {{"rms_stroke_in", 0.470, 2}, {"rms_accel_g", 0.0307, 2}, {"avg_flow_lbm_s", 0.115, 2.5}}},
      {0.11,
       {{"rms_stroke_in", 0.469, 2}, {"rms_accel_g", 0.0309, 2}, {"avg_flow_lbm_s", 0.115, 2.5}}},
      {0.09,
       {{"rms_stroke_in", 0.466, 2}, {"rms_accel_g", 0.0317, 2}, {"avg_flow_lbm_s", 0.115, 2.5}}},
      {0.07,
       {{"rms_stroke_in", 0.449, 2},
        {"rms_accel_g", 0.0356, 2},
        {"avg_flow_lbm_s", 0.114, 2.5},
        {"avg_flow_cfm", 92, 2.5}}},
  };
  for (const auto& [amax, expect] : rows) {
    Expect(RunModel("airmass", {{"valve.max_area", amax}}), expect, "Amax=" + std::to_string(amax));
  }
}

TEST(ReproductionTest, Table571InputLevel) {
  const double s = 1.0 / std::sqrt(10.0);
  Expect(RunModel("airmass", {{"input.scale", s}, {"actuator.mode", std::string("passive")}}),
         // 3 % on .17 and .015: the thesis prints two digits.
         {{"rms_stroke_in", 0.17, 3}, {"rms_accel_g", 0.015, 3}}, "1/10 passive");
  Expect(RunModel("airmass", {{"input.scale", s}}),
         {{"rms_stroke_in", 0.15, 3},
          {"rms_accel_g", 0.0095, 2},
          {"rms_force_lb", 290, 2},
          {"avg_flow_lbm_s", 0.039, 2.5},
          {"avg_flow_cfm", 31, 3}},
         "1/10 active");
}

TEST(ReproductionTest, Table452StrokeDisturbance) {
  struct Case {
    double kf, amplitude, frequency, peak_force;
  };
  // Tolerance 2 %: 3 digits printed; amplitude 0.7071 / 0.2357 in from the rms.
  for (const Case& c :
       {Case{0.00008, 0.7071, 1, 290}, Case{0.00008, 0.2357, 3, 267}, Case{0.00008, 0.7071, 3, 769},
        Case{0.0003, 0.7071, 1, 81}, Case{0.0003, 0.2357, 3, 80}, Case{0.0003, 0.7071, 3, 238}}) {
    Expect(RunModel("stroke-disturbance", {{"actuator.kf", c.kf},
                                           {"stroke.amplitude", c.amplitude},
                                           {"stroke.frequency", c.frequency}}),
           {{"peak_force_lb", c.peak_force, 2}}, "Table 4.5.2");
  }
  // Text of 4.5b, kf = 0.0003, 0.5 in rms: 3 Hz needs 0.07 in^2 (1 digit: 7 %). Its
  // 0.19 lbm/s and the 1 Hz 0.024 in^2, 0.065 lbm/s come out 2-3 % high, beyond their
  // 2-digit rounding: reported as not reproduced, not asserted.
  Expect(RunModel("stroke-disturbance", {{"stroke.frequency", 3.0}}), {{"peak_aeff_in2", 0.07, 7}},
         "4.5b 3 Hz");
  // Table 4.5.2's printed forces over its printed peak velocities (0.7071 in x 2 x 3.14
  // x 1 Hz) as damping: 783.7 and 218.9 lb-s/ft (2 % as the forces). The text's "on
  // the order of 1000 and 300" is not reproduced.
  Expect(RunModel("stroke-disturbance", {{"actuator.kf", 0.00008}}),
         {{"equivalent_damping_lb_s_ft", 783.7, 2}}, "4.5b damping, kf 8e-5");
  Expect(RunModel("stroke-disturbance", {{"actuator.kf", 0.0003}}),
         {{"equivalent_damping_lb_s_ft", 218.9, 2}}, "4.5b damping, kf 3e-4");
}

TEST(ReproductionTest, Section45bStepResponse) {
  // 95 % rise times read off Figures 4.5.2a-b: tolerance = 7 % (+-1 % of the step read
  // off a curve near 95 % is +-0.2 tau) plus the printed rounding ("0.03": 16.7 %,
  // "0.11": 4.5 %). The 0.26, 0.27 and 0.084 s rows are not reproduced
  // (docs/pneumatic.md).
  Expect(RunModel("valve-step", {{"actuator.kf", 0.0003}, {"step.force", 1414.0}}),
         {{"rise_time_s", 0.03, 23.7}}, "1414 lb");
  Expect(RunModel("valve-step", {{"actuator.kf", 0.0003}, {"step.force", 3000.0}}),
         {{"peak_aeff_in2", 0.9, 1}, {"peak_flow_lbm_s", 2.4, 2}}, "3000 lb");
  Expect(RunModel("valve-step", {{"actuator.kf", 0.00008}, {"step.force", 1414.0}}),
         {{"rise_time_s", 0.11, 11.5}}, "1414 lb, kf 8e-5");
}

TEST(ReproductionTest, Chapter5Studies) {
  // 5.3 bang-bang, 0.14 in^2: valve free to switch every step (dt 1 ms, 4 ms), and
  // a clocked valve of 0.01 s; 2 % (3 digits). Average flow "0.33 lbm/s": 3 %.
  Expect(RunModel("airmass", {{"valve.kind", std::string("bang-bang")},
                              {"valve.max_area", 0.14},
                              {"sim.dt", 0.001}}),
         {{"rms_accel_g", 0.0284, 2}, {"avg_flow_lbm_s", 0.33, 3}}, "bang-bang dt 1 ms");
  Expect(RunModel("airmass", {{"valve.kind", std::string("bang-bang")},
                              {"valve.max_area", 0.14},
                              {"sim.dt", 0.004}}),
         {{"rms_accel_g", 0.0306, 2}}, "bang-bang dt 4 ms");
  Expect(RunModel("airmass", {{"valve.kind", std::string("bang-bang")},
                              {"valve.max_area", 0.14},
                              {"valve.switch_time", 0.01}}),
         {{"rms_accel_g", 0.0337, 2}, {"avg_flow_lbm_s", 0.33, 3}}, "bang-bang 0.01 s");
  // 0.03 s: the flow reproduces; the "0.0463 g" lies between the clocked valve's
  // 0.0450 g and a minimum-dwell valve's 0.0502 g and is reported as not reproduced.
  Expect(RunModel("airmass", {{"valve.kind", std::string("bang-bang")},
                              {"valve.max_area", 0.14},
                              {"valve.switch_time", 0.03}}),
         {{"avg_flow_lbm_s", 0.33, 3}}, "bang-bang 0.03 s");
  // 5.4 pressure feedback: 0.0351 g (2 %).
  Expect(RunModel("airmass", {{"actuator.force_feedback", std::string("pressure")}}),
         {{"rms_accel_g", 0.0351, 2}}, "5.4");
  // 5.5 cylinder, 25 in^2 bore, 2.5 in^3 dead volume: 0.0512 lbm/s, 82 cfm/car (2 %).
  Expect(RunModel("airmass",
                  {{"actuator.kind", std::string("cylinder")}, {"actuator.dead_volume", 2.5}}),
         {{"avg_flow_lbm_s", 0.0512, 2}, {"avg_flow_cfm_per_car", 82, 2}}, "5.5 cylinder");
  // 5.5 one-tenth actuator (volumes, areas and C_v, C_a scaled by 1/10): 0.012 lb/s
  // (2 digits: 4 %).
  Expect(RunModel("airmass", {{"actuator.nominal_volume", 15.0},
                              {"actuator.avo", 2.73},
                              {"actuator.apo", 2.57},
                              {"actuator.cap", -0.39},
                              {"control.cv", -75.0},
                              {"control.ca", -3.33}}),
         {{"avg_flow_lbm_s", 0.012, 4}}, "5.5 one-tenth");
}

TEST(ReproductionTest, Section56Failures) {
  auto failure = [](const std::string& mode, double n) {
    return RunModel("airmass",
                    {{"failure", mode}, {"valve.max_area", 0.11}, {"actuator.polytropic_n", n}});
  };
  // Two digits printed (0.088, 0.065, 0.049, 0.057, 0.050): 2 %. The sealed chambers'
  // 0.088 g is the isothermal hypothesis (a diagnostic: the thesis' k = 1.4 gives
  // 0.105 g and is reported as not reproduced).
  Expect(failure("closed", 1.0), {{"rms_accel_g", 0.088, 2}}, "closed, isothermal");
  Expect(failure("supply", 1.4), {{"rms_accel_g", 0.065, 2}}, "supply");
  Expect(failure("atmosphere", 1.4), {{"rms_accel_g", 0.049, 2}}, "atmosphere");
  Expect(failure("split", 1.4), {{"rms_accel_g", 0.057, 2}, {"mean_stroke_in", 1.06, 2}}, "split");
  Expect(failure("zero-command", 1.4), {{"rms_accel_g", 0.050, 2}}, "zero command");
}

TEST(ReproductionTest, SizingFigures) {
  Expect(RunModel("pneumatic-sizing", {}),
         {{"nominal_pressure_ratio", 0.81, 1},
          {"piston_area_in2", 25, 3},
          {"displaced_volume_in3", 450, 0.1},
          {"accumulator_volume_ft3", 3, 2},
          {"specific_work_isothermal_hp_s_per_lbm", 118, 0.5},
          {"specific_work_adiabatic_hp_s_per_lbm", 166, 0.5},
          {"power_isothermal_hp_per_car", 27, 2},
          {"power_adiabatic_hp_per_car", 38, 2},
          {"power_coefficient_isothermal_psi", 268, 0.5},
          {"power_coefficient_adiabatic_psi", 378, 0.5},
          {"hydraulic_piston_area_in2", 6, 0.1},
          {"hydraulic_cylinder_volume_in3", 18, 0.1},
          {"hydraulic_peak_flow_in3_s", 108, 0.1},
          {"valve_resistance_psi_s_per_in3", 0.17, 2}},
         "sizing");
}

}  // namespace
}  // namespace railopt::pneumatic
