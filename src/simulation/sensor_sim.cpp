#include "sitenav/simulation/sensor_sim.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sitenav/localization/localizer.hpp"

namespace sitenav {

std::uint64_t mixSeed(std::uint64_t base, std::uint64_t index) {
  // SplitMix64 (Steele, Lea, Flood 2014) applied to base + golden-ratio steps: consecutive
  // indices give statistically unrelated 64-bit seeds.
  std::uint64_t z = base + 0x9E3779B97F4A7C15ULL * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double NormalStream::uniform() {
  // 53 random bits, shifted by half an ulp so 0 never occurs (log(0) below).
  return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
}

double NormalStream::operator()() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller: two independent N(0,1) from two uniforms.
  const double u1 = uniform(), u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * kPi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

namespace {
// Stream indices of mixSeed(run seed, i): fixed forever so seeds keep their meaning.
constexpr std::uint64_t kGpsStream = 101, kImuStream = 102, kOdoStream = 103, kGyroStream = 104,
                        kEpisodeStream = 105;
}  // namespace

SensorSimulator::SensorSimulator(const SensorConfig& config, std::uint64_t seed)
    : config_(config), seed_(seed) {
  std::string err;
  if (!validate(config_, &err)) throw std::invalid_argument("SensorConfig: " + err);
  reset(0.0);
}

void SensorSimulator::reset(double t0) {
  gps_noise_.seed(mixSeed(seed_, kGpsStream));
  imu_noise_.seed(mixSeed(seed_, kImuStream));
  odo_noise_.seed(mixSeed(seed_, kOdoStream));
  gyro_noise_.seed(mixSeed(seed_, kGyroStream));
  episode_rng_.seed(mixSeed(seed_, kEpisodeStream));
  t0_ = t0;
  gps_k_ = imu_k_ = odo_k_ = 0;
  gps_started_.fill(false);
  last_gps_t_.fill(t0);
  for (Vec2& e : gps_error_) e.setZero();
  quality_index_ = 2;
  float_episode_ = outage_episode_ = RandomEpisode{t0, t0};
  fixes_.clear();
  estimates_.clear();
}

namespace {
/// True when sample k of a sensor at `rate` is due at time t; advances k past t.
bool due(double t, double t0, double rate, std::int64_t& k) {
  // Tolerance of a microsecond so steps that land on the grid up to rounding count as due.
  constexpr double kEps = 1e-6;
  if (t0 + static_cast<double>(k) / rate > t + kEps) return false;
  // Skip samples that a coarse step jumped over: one measurement per step at most.
  const auto last = static_cast<std::int64_t>(std::floor((t + kEps - t0) * rate));
  k = (last >= k ? last : k) + 1;
  return true;
}
}  // namespace

void SensorSimulator::update(double t, const Pose2& truth, double true_speed, double true_yaw_rate,
                             Localizer& sink) {
  if (due(t, t0_, config_.odometry_rate_hz, odo_k_)) {
    const double v = true_speed * (1.0 + config_.odometry_scale_error) +
                     config_.odometry_speed_sigma * odo_noise_();
    const double w = true_yaw_rate + config_.gyro_bias + config_.gyro_sigma * gyro_noise_();
    sink.onOdometry(t, v, w);
  }
  if (due(t, t0_, config_.imu_rate_hz, imu_k_)) {
    const double yaw = truth.yaw + deg2rad(config_.imu_yaw_sigma_deg) * imu_noise_();
    sink.onImuYaw(t, normalizeAngle(yaw));
  }
  if (due(t, t0_, config_.gps_rate_hz, gps_k_)) emitGnss(t, truth, sink);
}

bool SensorSimulator::randomActive(double t, double rate_per_h, double mean_s, RandomEpisode& e) {
  if (!(rate_per_h > 0.0) || !(mean_s > 0.0)) return false;
  while (t >= e.end) {
    // Exponential gaps (Poisson arrivals) and exponential durations.
    e.start = e.end - std::log(episode_rng_.uniform()) * 3600.0 / rate_per_h;
    e.end = e.start - std::log(episode_rng_.uniform()) * mean_s;
  }
  return t >= e.start;
}

GnssQuality SensorSimulator::qualityAt(double t) {
  const GnssReceiverConfig& g = config_.gnss;
  if (!g.enabled) return GnssQuality::Single;
  GnssQuality q = g.nominal;
  auto worse = [&q](GnssQuality e) { q = std::max(q, e); };  // the enum runs best to worst
  for (const GnssEpisode& e : g.episodes)
    if (t >= e.t && t < e.t + e.duration_s) worse(e.quality);
  if (randomActive(t, g.float_rate_per_h, g.float_mean_s, float_episode_))
    worse(GnssQuality::RtkFloat);
  if (randomActive(t, g.outage_rate_per_h, g.outage_mean_s, outage_episode_))
    worse(GnssQuality::None);
  return q;
}

void SensorSimulator::emitGnss(double t, const Pose2& truth, Localizer& sink) {
  const GnssQuality quality = qualityAt(t);
  const double nx = gps_noise_(), ny = gps_noise_();
  if (quality == GnssQuality::None) return;  // an outage: no fix at all
  const std::size_t i = static_cast<std::size_t>(quality);
  const GnssQualityNoise noise = config_.gnssNoise(quality);
  const double sigma = noise.sigma_m;
  Vec2& err = gps_error_[i];
  if (noise.correlation_time_s > 0.0 && gps_started_[i]) {
    // First-order Gauss-Markov, exact discretisation: stationary std. dev. sigma,
    // autocorrelation exp(-dt / tau) whatever the fix interval (also across an episode of
    // another quality: the process ran on meanwhile).
    const double a = std::exp(-(t - last_gps_t_[i]) / noise.correlation_time_s);
    const double b = sigma * std::sqrt(std::max(0.0, 1.0 - a * a));
    err = a * err + b * Vec2(nx, ny);
  } else {
    err = sigma * Vec2(nx, ny);  // white, or the stationary start of the process
  }
  gps_started_[i] = true;
  last_gps_t_[i] = t;
  quality_index_ = i;
  const Vec2 fix = truth.position() + err;
  sink.onGnss(t, GnssFix{fix, quality, sigma});
  if (recording_) {
    fixes_.push_back({t, fix});
    estimates_.push_back(sink.estimate(t));
  }
}

}  // namespace sitenav
