#pragma once
/// \file The paper's "virtual localization sensor": the true pose, as it is (section IV).
#include "sitenav/localization/localizer.hpp"

namespace sitenav {

/// Returns the simulator's true pose (onTruth); between two truths it extrapolates straight
/// ahead with the last true speed. Covariance zero.
class ExactLocalizer final : public Localizer {
 public:
  void reset(double t, const Pose2& initial) override;
  void onTruth(double t, const Pose2& truth, double speed) override;
  Estimate estimate(double t) const override;

 private:
  double t_ = 0.0;
  Pose2 pose_;
  double speed_ = 0.0;
};

}  // namespace sitenav
