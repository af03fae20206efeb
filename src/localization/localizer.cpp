#include "sitenav/localization/localizer.hpp"

#include "sitenav/localization/ekf.hpp"
#include "sitenav/localization/exact_localizer.hpp"
#include "sitenav/localization/sensor_config.hpp"
#include "sitenav/localization/simple_localizer.hpp"

namespace sitenav {

const char* toString(LocalizationMode m) {
  switch (m) {
    case LocalizationMode::Exact:
      return "exact";
    case LocalizationMode::Simple:
      return "simple";
    case LocalizationMode::Ekf:
      return "ekf";
  }
  return "unknown";
}

std::optional<LocalizationMode> localizationModeFromString(const std::string& s) {
  if (s == "exact") return LocalizationMode::Exact;
  if (s == "simple") return LocalizationMode::Simple;
  if (s == "ekf") return LocalizationMode::Ekf;
  return std::nullopt;
}

std::unique_ptr<Localizer> makeLocalizer(LocalizationMode mode, double gps_sigma, double yaw_sigma,
                                         const EkfConfig& ekf) {
  SensorConfig sensors;
  sensors.gps_sigma_m = gps_sigma;
  sensors.imu_yaw_sigma_deg = rad2deg(yaw_sigma);
  return makeLocalizer(mode, sensors, ekf);
}

std::unique_ptr<Localizer> makeLocalizer(LocalizationMode mode, const SensorConfig& sensors,
                                         const EkfConfig& ekf) {
  switch (mode) {
    case LocalizationMode::Exact:
      return std::make_unique<ExactLocalizer>();
    case LocalizationMode::Simple:
      return std::make_unique<SimpleLocalizer>(sensors.gps_sigma_m,
                                               deg2rad(sensors.imu_yaw_sigma_deg));
    case LocalizationMode::Ekf: {
      EkfNoise noise;
      noise.gps_sigma = sensors.gps_sigma_m;
      noise.yaw_sigma = deg2rad(sensors.imu_yaw_sigma_deg);
      noise.speed_sigma = sensors.odometry_speed_sigma;
      noise.gyro_sigma = sensors.gyro_sigma;
      for (const GnssQuality q :
           {GnssQuality::RtkFixed, GnssQuality::RtkFloat, GnssQuality::Single})
        noise.gnss_correlation_time_s[static_cast<std::size_t>(q)] =
            sensors.gnssNoise(q).correlation_time_s;
      return std::make_unique<EkfLocalizer>(noise, ekf);
    }
  }
  return std::make_unique<ExactLocalizer>();
}

}  // namespace sitenav
