// Tests of src/vehicle/vehicle_spectra_adapter.*: output spectra as a model
// capability (Model::spectral()), present for the vehicle and absent for a
// model without spectra.
#include <railopt/vehicle/vehicle_spectra_adapter.h>

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <railopt/analytic/oscillator_model.h>
#include <railopt/core/error.h>
#include <railopt/vehicle/modes_model.h>
#include <railopt/vehicle/vehicle_model.h>

namespace railopt::vehicle {
namespace {

TEST(SpectralCapability, AModelWithoutSpectraHasNone) {
  const analytic::OscillatorModel oscillator;
  EXPECT_EQ(oscillator.spectral(), nullptr);
  const ModesModel modes;
  EXPECT_EQ(modes.spectral(), nullptr);
}

TEST(SpectralCapability, TheVehicleOffersItsOutputSpectra) {
  const VehicleModel model;
  const SpectralModel* spectra = model.spectral();
  ASSERT_NE(spectra, nullptr);
  const std::vector<SpectralOutput> outputs = spectra->Outputs();
  ASSERT_EQ(outputs.size(), 11u);
  EXPECT_EQ(outputs.front().name, "front_accel_g");
  EXPECT_EQ(outputs.front().unit, "g");
  std::vector<std::string> names;
  for (const auto& o : outputs) {
    names.push_back(o.name);
    EXPECT_FALSE(o.unit.empty()) << o.name;
  }
  EXPECT_NO_THROW(spectra->CheckOutputs(names));
  try {
    spectra->CheckOutputs({"front_accel_g", "front_jerk_g"});
    ADD_FAILURE() << "an unknown output was accepted";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("front_jerk_g"), std::string::npos) << e.what();
  }
}

TEST(SpectralCapability, VehicleSpectraAreThoseOfComputeVehicleSpectra) {
  const VehicleModel model;
  ParameterSet parameters(&model.schema());
  parameters.Set("operation.speed_mph", 80.0, {});
  const std::vector<double> f_hz = {0.5, 1.0, 3.2, 8.0};
  std::vector<std::vector<double>> psd;
  std::string reason;
  ASSERT_EQ(model.spectral()->Compute(parameters, f_hz, {"rear_stroke_in", "front_accel_g"}, &psd,
                                      &reason),
            EvaluationStatus::kOk)
      << reason;
  VehicleDesign design = DesignFromParameters(parameters);
  design.compute_critical_speed = false;
  const VehicleSpectra direct = ComputeVehicleSpectra(design, f_hz);
  ASSERT_EQ(psd.size(), 2u);
  EXPECT_EQ(psd[0], direct.rear_stroke_in);
  EXPECT_EQ(psd[1], direct.front_accel_g);
}

TEST(SpectralCapability, ParametersTheDesignRejectsAreAnInfeasibleDesign) {
  const VehicleSpectraAdapter spectra;
  const VehicleModel model;
  ParameterSet parameters(&model.schema());
  // A measured track without its file: DesignFromParameters throws a UserError.
  parameters.Set("track.kind", std::string("measured"), {});
  std::vector<std::vector<double>> psd;
  std::string reason;
  EXPECT_EQ(spectra.Compute(parameters, {1.0}, {"front_accel_g"}, &psd, &reason),
            EvaluationStatus::kInfeasibleDesign);
  EXPECT_NE(reason.find("track.file"), std::string::npos) << reason;
}

}  // namespace
}  // namespace railopt::vehicle
