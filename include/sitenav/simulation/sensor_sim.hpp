#pragma once
/// \file Simulated GPS receiver, IMU yaw, wheel odometry and gyro (paper section IV: the
/// virtual sensors; beyond the paper: correlated GPS noise, odometry scale error, gyro bias).
/// Every sensor draws from its own random stream derived from one run seed, so a run is
/// reproducible from its seed alone and adding a sensor never changes another's noise.
#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "sitenav/core/pose.hpp"
#include "sitenav/localization/estimate.hpp"
#include "sitenav/localization/sensor_config.hpp"

namespace sitenav {

class Localizer;

/// SplitMix64 finaliser of (base, index): independent-looking seeds for run i or stream i.
std::uint64_t mixSeed(std::uint64_t base, std::uint64_t index);

/// Standard normal deviates from a 64-bit Mersenne Twister, computed here (not by
/// std::normal_distribution, whose algorithm differs between standard libraries) so a seed
/// gives the same numbers everywhere.
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed = 0) : rng_(seed) {}
  void seed(std::uint64_t s) {
    rng_.seed(s);
    has_spare_ = false;
  }
  double operator()();  ///< one N(0, 1) deviate
  /// Uniform in (0, 1).
  double uniform();

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// One simulated GPS fix (kept for pictures).
struct GpsFix {
  double t = 0.0;  ///< [s]
  Vec2 position;   ///< [m] measured
};

/// Emits the measurements that fall due at each simulator step to a localizer.
/// Measurement times lie on a fixed grid t0 + k / rate per sensor (first at t0), stamped with
/// the step time at which they fall due (a step of dt delays a measurement by < dt).
class SensorSimulator {
 public:
  /// \param config checked by validate(); \param seed the run seed.
  /// \throws std::invalid_argument when validate(config) fails (programmer error: loaders
  /// validate first and report InputError).
  SensorSimulator(const SensorConfig& config, std::uint64_t seed);

  /// Restarts all sensors at time t0 with the streams re-seeded from the constructor's seed.
  void reset(double t0);
  /// Call once per simulator step with the true state; sends every due measurement to `sink`
  /// in the order odometry (speed + yaw rate), IMU yaw, GPS.
  /// \param true_speed [m/s] signed, \param true_yaw_rate [rad/s].
  void update(double t, const Pose2& truth, double true_speed, double true_yaw_rate,
              Localizer& sink);

  /// When on, every GPS fix and the localizer's estimate just after it are kept.
  void setRecording(bool on) { recording_ = on; }
  const std::vector<GpsFix>& gpsFixes() const { return fixes_; }
  const std::vector<Estimate>& estimatesAtFixes() const { return estimates_; }
  const SensorConfig& config() const { return config_; }

  /// The current GPS error [m] of the quality of the last fix (the Gauss-Markov state; the last
  /// white draw otherwise).
  const Vec2& gpsError() const { return gps_error_[quality_index_]; }
  /// The receiver's fix quality at time t (nominal, or the worst of the episodes active then).
  /// Call with non-decreasing t (the random episodes are drawn as time goes on).
  GnssQuality qualityAt(double t);

 private:
  /// A Poisson process of episodes: the current or next one is [start, end).
  struct RandomEpisode {
    double start = 0.0, end = 0.0;
  };
  bool randomActive(double t, double rate_per_h, double mean_s, RandomEpisode& e);
  void emitGnss(double t, const Pose2& truth, Localizer& sink);

  SensorConfig config_;
  std::uint64_t seed_;
  NormalStream gps_noise_, imu_noise_, odo_noise_, gyro_noise_, episode_rng_;
  double t0_ = 0.0;
  std::int64_t gps_k_ = 0, imu_k_ = 0, odo_k_ = 0;  ///< index of the next due sample per sensor
  // One Gauss-Markov error state per fix quality (rtk_fixed, rtk_float, single): each quality's
  // error is its own process, so a float episode does not inherit the fixed error.
  std::array<double, 3> last_gps_t_{};
  std::array<bool, 3> gps_started_{};
  std::array<Vec2, 3> gps_error_{Vec2::Zero(), Vec2::Zero(), Vec2::Zero()};
  std::size_t quality_index_ = 2;
  RandomEpisode float_episode_, outage_episode_;
  bool recording_ = false;
  std::vector<GpsFix> fixes_;
  std::vector<Estimate> estimates_;
};

}  // namespace sitenav
