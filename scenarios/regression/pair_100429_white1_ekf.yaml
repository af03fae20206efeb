# Regression (issue 24): tools/crossing_eval --families pair --first-seed 100429 --last-seed 100429
# --templates scenarios/heldout/white1_ekf.yaml --dump-dir D (Thor, 1 m; white 1 m GNSS, EKF).
# Two trucks shuttle on one slanted lane; the route backs through it along 20 m of the trucks'
# corridors. With their plans published (git 1e92f72), the machine entered while a braking stop
# outside the corridors was left, fell behind the guard's prediction, the guard's emergency choice
# stopped it in the lane, and it stood there 18 s until the first truck drove into it (a contact
# at 119 s). Standing in a published plan's corridor with no hold left is cornered, as for an
# unknown plan: the machine backs off the way it came. Expected: no contact.
localization: {mode: ekf, gps_sigma_m: 1.0}
simulation: {dt_s: 0.01, max_time_s: 1800, seed: 17292956809136346879}
map: pair_100429.grid
start:
  x: 15.877243181935912
  y: 57.380034295859289
  yaw_deg: -109.4804425919652
goal:
  x: 36.907783605889627
  y: 56.322856023577877
  yaw_deg: -125.42745638053484
movers:
  - length: 9.8720135255576213
    width: 3.0466430327898264
    speed: 1.8397258838011494
    start_t: 12.658464597096856
    loop: true
    max_speed: 2.3167855322180242
    path:
      -
        - 33.772124933977011
        - 4.2007254011141981
      -
        - 21.665989045715943
        - 77.714239770598979
  - length: 9.8720135255576213
    width: 3.0466430327898264
    speed: 1.6158917404594328
    start_t: 23.591007938181818
    loop: true
    path:
      -
        - 33.772124933977011
        - 4.2007254011141981
      -
        - 21.665989045715943
        - 77.714239770598979
