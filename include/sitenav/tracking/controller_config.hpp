#pragma once
/// \file Every tunable of the path follower (paper section III), defaults in exactly
/// this one place. The values were tuned on the simulated Thor (the actuators of core/vehicle.hpp);
/// the method and the figures are in docs/TRACKING.md.
namespace sitenav {

struct ControllerConfig {
  // --- look-ahead point, equation 10: l = (l_b + l_v |v|, 0) in the RCS --------------------------
  /// l_b [m] static part (covers the steering dead time and lag); the follower caps it at the
  /// machine's minimum turning radius (forMachine, lateral_controller.hpp)
  double look_ahead_base = 2.5;
  double look_ahead_speed = 1.0;  ///< l_v [s] speed-proportional part

  // --- steering law, equation 11
  // -------------------------------------------------------------------
  double kp1 = 1.0;              ///< overall gain [-]
  double kp2 = 0.4;              ///< lateral gain [1/s] (argument of atan is kp2 d_e / v)
  double ki = 0.02;              ///< integral gain [1/s^2]
  double kd = 0.0;               ///< derivative gain [-]
  double integral_window = 5.0;  ///< T [s] sliding window of the lateral-error integral
  double min_speed = 0.3;        ///< [m/s] substitute for |v| below it in atan(... / v)
  /// Beyond the paper: share of the path curvature fed forward as atan(L k sgn v) [-], k taken
  /// feedforward_preview_time ahead of the rear axle's projection. 0 = the paper's equation 11.
  double curvature_feedforward = 1.0;
  double feedforward_preview_time = 0.6;  ///< [s] ~ dead time + lag + filter delay of the steering
  /// Beyond the paper: subtract from d_e and theta_e the errors the look-ahead point would show
  /// if the machine sat exactly on the path (rear axle on it, heading along it). On a bend the
  /// straight look-ahead ray leaves the path even when tracking is perfect; without this the
  /// controller steers too hard and cuts corners on the inside (the paper's observation).
  bool curvature_compensation = true;
  int error_filter_samples = 3;       ///< moving average length on d_e and theta_e [samples]
  int steering_filter_samples = 3;    ///< moving average length on the steering output [samples]
  double rate_hz = 20.0;              ///< [Hz] controller rate (the simulator calls step() at it)
  double closest_point_window = 6.0;  ///< [m] arc-length window of the warm-started closest point

  // --- speed profile
  // ----------------------------------------------------------------------------------
  double cruise_speed_forward = 1.4;       ///< [m/s] capped by the vehicle's max forward speed
  double cruise_speed_backward = 0.8;      ///< [m/s] capped by the vehicle's max backward speed
  double acceleration = 0.4;               ///< [m/s^2] planned acceleration (<= vehicle limit)
  double deceleration = 0.3;               ///< [m/s^2] planned braking toward each segment end
  double max_lateral_acceleration = 0.25;  ///< [m/s^2] v <= sqrt(a_lat / |k|)
  double curvature_preview = 3.0;          ///< [m] the curvature limit looks this far ahead
  /// Share of the steering actuator's rate (VehicleParams::max_steering_rate) the path itself may
  /// demand: v <= share * rate / |d delta / ds|, with delta = atan(wheelbase * k) along the path,
  /// so a curvature step is driven slowly enough to steer through it. 0 = no such limit.
  double steering_rate_share = 0.5;
  /// [m] spread over the actuator's lag window, a curvature step makes the heading overshoot
  /// (about the step times half the distance driven while the steering turns, times the footprint
  /// radius at the far corner); where the site (the follower's map) leaves less room than that
  /// plus this margin, the lag window is driven slowly enough for it to fit (at least at a
  /// creep). 0 = off.
  double steering_overshoot_margin = 0.15;
  double profile_spacing = 0.25;  ///< [m] resolution of the precomputed speed profile
  double creep_speed = 0.12;      ///< [m/s] final fine approach speed at each segment end
  double creep_distance = 1.0;    ///< [m] length of the fine approach before a stop

  // --- arrival
  // ---------------------------------------------------------------------------------------
  double standstill_speed = 0.01;  ///< [m/s] |v| below it counts as standing
  double stop_margin = 0.01;       ///< [m] extra distance added to the predicted stopping distance
  /// [s] standstill at the start of every segment (gear change): the steering is already set for
  /// the new segment while the machine stands, so it does not start with straight wheels.
  double segment_start_hold = 1.0;
  /// [m] final estimate within it -> reached, else stopped short (the acceptance bound; the
  /// follower first corrects towards the vehicle's tighter arrival tolerance, see below).
  double goal_position_tolerance = 0.3;
  double goal_heading_tolerance_deg = 3.0;  ///< [deg] final heading within it -> reached

  // --- on the mark: corrections (beyond the paper) ----------------------------------------------
  // Standing at the end of the last segment with the estimate outside the vehicle's arrival
  // tolerance (VehicleParams::arrival_tolerance_m / _deg), the follower drives a re-approach, as
  // parking systems do: away from the target against the arrival direction to a pre-pose
  // correction_distance before it (an S-curve that takes out the lateral and heading offset), then
  // straight onto the target. Each candidate is checked against the site (clearance as the
  // uncertainty rule below asks) and the steering limit; none fits: no correction.
  int max_corrections = 3;  ///< re-approaches per run; 0 = accept the first stop
  /// [m] pre-pose distance before the target; <= 0 = 2 wheelbases + look_ahead_base (Thor 8.1 m).
  /// Shorter candidates (x0.7, x0.5) are tried when the first does not fit.
  double correction_distance = 0.0;
  /// [-] correct only while the estimate's position std. dev. is below this share of the arrival
  /// tolerance: a correction cannot do better than the estimate knows.
  double correction_max_sigma_share = 1.0;

  // --- uncertainty: never drive where it does not fit (beyond the paper) -----------------------
  // The machine moves only where its footprint, grown by uncertainty_k x sigma_fp, keeps
  // uncertainty_clearance_m from every obstacle of the site map: sigma_fp = sigma_pos (largest axis
  // of the estimate's position covariance) + r x sigma_yaw, r the footprint corner farthest from
  // the rear axle. It checks the pose it stands at and the planned poses uncertainty_horizon ahead;
  // it slows so that it can stop before the first that does not fit, stops there and waits
  // (standing lets the fixes average) while sigma_fp still shrinks by 0.5 % per settle_check_time,
  // at most uncertainty_wait_max_s, then reports stopped_uncertain. Having stopped, it moves on
  // only when (k + 1) sigma_fp fits, or k sigma_fp once waiting no longer shrinks sigma_fp. Needs
  // the site map (PathFollower's clearance checker); 0 = off (the paper's follower).
  double uncertainty_k = 3.0;  ///< [-] k (3: 0.13 % one-sided per look for an honest sigma)
  /// [-] k where the machine's footprint (by the estimate) lies in a mover's lane proper
  /// (PathFollower::setInMoverLane; min(uncertainty_k, this), no hysteresis): stopping there to
  /// wait for a better fix is the larger risk, so the rule stops the machine only where even
  /// this many sigma do not fit. Where the guard says drive on out of the lane (a mover is
  /// coming: PathFollower::setInMoverLane's must_leave), none: only the estimate's footprint.
  double uncertainty_k_in_corridor = 1.0;
  double uncertainty_clearance_m = 0.05;  ///< [m] what the grown footprint keeps
  double uncertainty_wait_max_s = 300.0;  ///< [s] longest wait for the uncertainty to fit
  double uncertainty_horizon =
      0.0;  ///< [m] look-ahead of the check; <= 0 = the stopping distance at cruise + 2 m
  /// [s] longest hold at a segment's start (where the machine stands anyway, on its plan) for the
  /// segment's narrowest place to fit (k + 1) sigma_fp, while standing still shrinks sigma_fp:
  /// the fixes average where the machine is on its path, not after a noisy drive has taken it
  /// off the path next to an obstacle. 0 = none.
  double uncertainty_start_hold_s = 120.0;

  // --- settling in noisy localization (beyond the paper) ----------------------------------------
  // A filtered estimate (EKF) knows the position only to its covariance while driving; standing
  // still, the GPS fixes average its position error down (no slip without motion). The follower
  // therefore stops settle_distance before the end of the last segment (or holds at that segment's
  // start when it is shorter), waits until the estimate's position standard deviation
  // sigma = sqrt(largest eigenvalue of covariance[x, y]) is below settle_sigma, then drives the
  // rest at a capped speed, correcting the lateral offset the settled estimate reveals.
  // Nothing changes when sigma is already below settle_sigma (exact localization) or above
  // settle_max_sigma (a localizer that reports its raw sensor noise, e.g. `simple`, cannot
  // average by standing).
  bool settle = true;              ///< false = never settle
  double settle_distance = 8.0;    ///< [m] the settle stop lies this far before the target
  double settle_sigma = 0.04;      ///< [m] hold until the position std. dev. is below it
  double settle_max_sigma = 0.75;  ///< [m] no settle stop when the std. dev. is above it
  double settle_max_time = 120.0;  ///< [s] longest settle hold
  /// [s] the hold also ends when the std. dev. fell by less than 2 % over this long (waiting
  /// no longer helps).
  double settle_check_time = 5.0;
  double settle_approach_speed = 0.5;  ///< [m/s] speed cap from the settle stop to the target
  /// Moving average of the measured speed [samples] for the standstill test (a noisy wheel-speed
  /// reading must not fake a standstill while the machine still rolls) and, the smaller of it and
  /// the latest sample, for the stop prediction.
  int speed_filter_samples = 10;

  // --- aborts
  // --------------------------------------------------------------------------------------------
  /// [m] rear-axle distance from the path that aborts; the limit actually used is
  /// max(max_lateral_error, lateral_abort_sigmas * sigma_lat), sigma_lat = the estimate's std.
  /// dev. across the path, so a noisy estimate widens it by itself.
  double max_lateral_error = 3.0;
  double lateral_abort_sigmas = 6.0;  ///< [-] see max_lateral_error (a per-step test: 6 sigma keeps
                                      ///< false aborts below 1e-5 per run of thousands of steps)
  double no_progress_time = 30.0;     ///< [s] no 0.1 m of progress for this long aborts
  double localization_timeout = 1.0;  ///< [s] invalid estimates for this long abort
};

}  // namespace sitenav
