#include "sitenav/localization/sensor_config.hpp"

#include <cmath>
#include <sstream>

namespace sitenav {

namespace {
bool fail(std::string* error, const char* key, double value, const char* rule) {
  if (error) {
    std::ostringstream os;
    os << key << " = " << value << ": " << rule;
    *error = os.str();
  }
  return false;
}
}  // namespace

const char* toString(GnssQuality q) {
  switch (q) {
    case GnssQuality::RtkFixed:
      return "rtk_fixed";
    case GnssQuality::RtkFloat:
      return "rtk_float";
    case GnssQuality::Single:
      return "single";
    case GnssQuality::None:
      return "none";
  }
  return "unknown";
}

std::optional<GnssQuality> gnssQualityFromString(const std::string& s) {
  for (GnssQuality q :
       {GnssQuality::RtkFixed, GnssQuality::RtkFloat, GnssQuality::Single, GnssQuality::None})
    if (s == toString(q)) return q;
  return std::nullopt;
}

bool validate(const SensorConfig& c, std::string* error) {
  struct NonNegative {
    const char* key;
    double value;
  };
  const NonNegative sigmas[] = {
      {"gps_sigma_m", c.gps_sigma_m},
      {"gps_correlation_time_s", c.gps_correlation_time_s},
      {"imu_yaw_sigma_deg", c.imu_yaw_sigma_deg},
      {"odometry_speed_sigma", c.odometry_speed_sigma},
      {"gyro_sigma", c.gyro_sigma},
  };
  for (const auto& s : sigmas)
    if (!std::isfinite(s.value) || s.value < 0.0)
      return fail(error, s.key, s.value, "must be a finite number >= 0");
  const NonNegative rates[] = {
      {"gps_rate_hz", c.gps_rate_hz},
      {"imu_rate_hz", c.imu_rate_hz},
      {"odometry_rate_hz", c.odometry_rate_hz},
  };
  for (const auto& r : rates)
    if (!std::isfinite(r.value) || r.value <= 0.0 || r.value > 10000.0)
      return fail(error, r.key, r.value, "must be a rate in (0, 10000] Hz");
  if (!std::isfinite(c.odometry_scale_error) || std::abs(c.odometry_scale_error) >= 0.5)
    return fail(error, "odometry_scale_error", c.odometry_scale_error,
                "must be a relative error in (-0.5, 0.5)");
  if (!std::isfinite(c.gyro_bias) || std::abs(c.gyro_bias) > 1.0)
    return fail(error, "gyro_bias", c.gyro_bias, "must be a finite rate within [-1, 1] rad/s");
  for (const GnssQuality q : {GnssQuality::RtkFixed, GnssQuality::RtkFloat, GnssQuality::Single}) {
    const GnssQualityNoise& n = c.gnss.noise(q);
    if (!std::isfinite(n.sigma_m) || n.sigma_m <= 0.0 || !std::isfinite(n.correlation_time_s) ||
        n.correlation_time_s < 0.0)
      return fail(error, toString(q), n.sigma_m, "needs sigma_m > 0 and correlation_time_s >= 0");
  }
  if (c.gnss.enabled && c.gnss.nominal == GnssQuality::None)
    return fail(error, "gnss.nominal", 0.0, "must be a fix quality, not none");
  if (c.imu_yaw_sigma_deg > 180.0)
    return fail(error, "imu_yaw_sigma_deg", c.imu_yaw_sigma_deg, "must be <= 180");
  return true;
}

}  // namespace sitenav
