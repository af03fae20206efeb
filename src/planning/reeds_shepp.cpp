/// \file Reeds-Shepp and Dubins shortest paths, written from the geometry of the two papers.
///
/// Every word is solved in the normalised frame of the start pose: start at the origin with
/// heading 0, turning radius 1, goal (x, y, phi). A word is a sequence of pieces with signed
/// lengths: the sign is the gear (+ forward, - backward) and a piece with steer k (+1 left,
/// 0 straight, -1 right) changes the heading by k * (signed length). With that one rule the
/// forward and the backward motion on an arc stay on the same circle (the one on the side the
/// wheels are turned to), which is what makes the symmetries below exact.
///
/// Notation of the derivations (complex plane, z = x + i y): the centre of the left circle
/// through a pose (p, h) is p + i e^{ih}, of the right circle p - i e^{ih}. Passing from one
/// circle to the tangent circle of the other turning direction at heading h moves the centre by
/// +-2 i e^{ih}; a straight piece of signed length u moves it by u e^{ih}. Requiring the last
/// circle's centre to equal the goal's circle centre gives one complex equation in the two
/// unknown lengths; the last length follows from the heading balance.
///
/// Symmetries (Reeds-Shepp 1990, section 8): if word W with lengths l goes from 0 to (x, y, phi)
///   - timeflip: W with lengths -l goes to (-x, y, -phi),
///   - reflect:  W with L and R swapped goes to (x, -y, -phi),
///   - backwards: W in reverse order goes to (x cos phi + y sin phi, x sin phi - y cos phi, phi).
/// So each base formula below, evaluated at the four (timeflip x reflect) images of the goal
/// (and for CCC and CCSC also at the four images of the backwards goal) covers the 48 words of
/// the paper's sufficient family: CSC, C|C|C, C|CC, CC|C, CC|CC, C|CC|C, C|C_{pi/2}SC,
/// CSC_{pi/2}|C, C|C_{pi/2}SC_{pi/2}|C. Two kinds of extra candidates only make the search
/// robust, never wrong (every signed-length word is a drivable path): the cusp-free CCC words
/// and, for lengths within kSlack of a family's sign condition, clamped and snapped variants.
/// The chosen word is integrated in closed form from the start pose and must land on the goal
/// (kEndTol) before it is returned; otherwise the next shortest is tried.
///
/// Formula numbers refer to section 8 of J. A. Reeds, L. A. Shepp, "Optimal paths for a car
/// that goes both forwards and backwards", Pacific J. Math. 145(2), 1990; the derivations in the
/// comments are this file's own (centre-difference equations above).
#include "sitenav/planning/reeds_shepp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sitenav {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kHalfPi = 0.5 * kPi;
/// [normalised units] pieces shorter than this are dropped: moving the end by at most
/// kZero * radius, far below the 1e-9 guarantee for any sane radius.
constexpr double kZero = 1e-12;
/// [normalised units] sign slack of the families' conditions (t >= 0, u <= 0, ...). Near a
/// degenerate goal (a few 1e-6 radii away, a goal on the straight line up to the rounding of
/// its coordinates) an angle from atan2 of two tiny numbers carries an error of order
/// (coordinate rounding) / (distance), so a length that is truly 0 may come out as -1e-10.
/// A length with the wrong sign by less than this adds candidates: as computed (always an
/// exact path, with a micro-cusp: any signed lengths of a word are drivable), clamped to 0, and
/// with every arc this short snapped to 0 (a goal 1e-6 m ahead and 1e-14 m to the side is
/// reached by the straight line to within the self-check's tolerance; its exact answer is a
/// micro-manoeuvre of sqrt(1e-14 r) length). The end-pose self-check decides.
constexpr double kSlack = 1e-6;
/// [normalised units] candidates whose total lengths differ by less than this are ties; the
/// one with fewer cusps, then fewer pieces, wins (a straight drive should not come out as
/// S + a 1e-17 arc or with a zero-length cusp).
constexpr double kTie = 1e-11;
/// [m], [rad] end-pose acceptance of the self-check (the public guarantee is 1e-9).
constexpr double kEndTol = 5e-10;

constexpr int kMaxPieces = 5;
constexpr int kMaxCandidates = 160;

constexpr std::int8_t kL = 1;
constexpr std::int8_t kS = 0;
constexpr std::int8_t kR = -1;

/// One candidate word in the normalised frame.
/// (No member initialisers: the pool's 160 words would be zeroed on every query.)
struct Word {
  std::array<std::int8_t, kMaxPieces> steer;
  std::array<double, kMaxPieces> len;  ///< signed, radius 1
  int n;
  double total;   ///< sum of |len|
  int cusps;      ///< gear changes between non-negligible pieces
  int pieces;     ///< non-negligible pieces
  bool rejected;  ///< failed the end-pose self-check
};

/// (-pi, pi] by at most a few branches: every argument here is a sum of a handful of angles
/// already in (-pi, pi] (cheaper than fmod in the inner loop).
inline double wrapPi(double a) {
  while (a > kPi) a -= kTwoPi;
  while (a <= -kPi) a += kTwoPi;
  return a;
}

/// [0, 2pi) for Dubins' forward-only arcs (a value just below 2pi may be the rounding noise of a
/// zero arc; dubinsAdd also tries it as 0).
inline double wrapTwoPi(double a) {
  while (a >= kTwoPi) a -= kTwoPi;
  while (a < 0.0) a += kTwoPi;
  return a;
}

/// Fixed-capacity candidate pool: shortestReedsShepp allocates only the returned vector.
struct Pool {
  std::array<Word, kMaxCandidates> words;
  int count = 0;
  /// Shortest total added so far; families whose lower bound exceeds it are skipped before
  /// their expensive trigonometry (unless `prune` is off: the retry after a failed self-check).
  double best = std::numeric_limits<double>::infinity();
  bool prune = true;

  /// True if a word of at least `bound` total length cannot win (nor its clamped or snapped
  /// variants, which are shorter by at most a few kSlack).
  bool hopeless(double bound) const { return prune && bound - 5.0 * kSlack > best + kTie; }

  /// Adds a word given its steering pattern and signed lengths; `reflect` swaps L and R,
  /// `flip` negates the lengths (timeflip), `reverse` reverses the order (backwards).
  /// Only `exact` words (lengths as the formulas gave them) lower the pruning bound: a clamped
  /// or snapped variant may fail the self-check and must not hide the word that passes.
  template <std::size_t N>
  void add(const std::array<std::int8_t, N>& pattern, const std::array<double, N>& lengths,
           bool flip, bool reflect, bool reverse, bool exact = true) {
    if (count >= kMaxCandidates) return;  // cannot happen with the families below
    Word& w = words[static_cast<std::size_t>(count)];
    w.n = static_cast<int>(N);
    w.total = 0.0;
    w.cusps = 0;
    w.pieces = 0;
    w.rejected = false;
    int last_gear = 0;
    for (std::size_t i = 0; i < N; ++i) {
      const std::size_t j = reverse ? N - 1 - i : i;
      const std::int8_t st = reflect ? static_cast<std::int8_t>(-pattern[j]) : pattern[j];
      const double l = flip ? -lengths[j] : lengths[j];
      if (!std::isfinite(l)) return;
      w.steer[i] = st;
      w.len[i] = l;
      const double al = std::abs(l);
      w.total += al;
      if (al > kZero) {
        const int g = l > 0.0 ? 1 : -1;
        if (last_gear != 0 && g != last_gear) ++w.cusps;
        last_gear = g;
        ++w.pieces;
      }
    }
    if (exact) best = std::min(best, w.total);
    ++count;
  }

  /// Adds a word whose family requires the sign `spec[i]` (+1: >= 0, -1: <= 0, 0: any) of
  /// each length; see kSlack for the near-zero wrong signs.
  template <std::size_t N>
  void addChecked(const std::array<std::int8_t, N>& pattern, const std::array<double, N>& lengths,
                  const std::array<std::int8_t, N>& spec, bool flip, bool reflect, bool reverse) {
    double total = 0.0;
    for (const double l : lengths) total += std::abs(l);
    if (hopeless(total - static_cast<double>(N) * kSlack)) return;  // nor can its variants win
    std::array<double, N> clamped = lengths;
    std::array<double, N> snapped = lengths;
    bool any_clamped = false, any_snapped = false;
    for (std::size_t i = 0; i < N; ++i) {
      const double l = lengths[i];
      if (pattern[i] != kS && l != 0.0 && std::abs(l) <= kSlack) {  // arcs only
        snapped[i] = 0.0;
        any_snapped = true;
      }
      if (spec[i] * l >= 0.0) continue;
      if (std::abs(l) > kSlack) return;
      clamped[i] = 0.0;
      any_clamped = true;
    }
    add(pattern, lengths, flip, reflect, reverse);
    if (any_clamped) add(pattern, clamped, flip, reflect, reverse, false);
    if (any_snapped && snapped != clamped) add(pattern, snapped, flip, reflect, reverse, false);
  }
};

/// A vector between two circle centres, with the functions of it that the formulas need,
/// each computed on first use only: the pruning skips most of them for far goals, and the two
/// images that share the vector (identity and timeflip, or reflect and both) share them all
/// except the direction, which mirroring maps to pi - theta.
struct CentreDiff {
  double xi = 0.0, eta = 0.0;
  double rho2 = 0.0;    ///< squared length
  double rho = 0.0;     ///< length
  double rho2m4 = 0.0;  ///< rho2 - 4 without cancellation (the CSC words with opposite turns)
  double w = 0.0;       ///< sqrt(rho2m4) if rho2m4 >= 0

  /// `eta_plus2` = y + 2, passed in because the caller can form it without cancellation.
  void set(double x, double y, double eta_plus2) {
    xi = x;
    eta = y;
    rho2 = x * x + y * y;
    rho = std::sqrt(rho2);
    rho2m4 = x * x + (y - 2.0) * eta_plus2;
    w = rho2m4 > 0.0 ? std::sqrt(rho2m4) : 0.0;
    have_ = 0;
  }
  /// arg of the vector [rad].
  double theta() const {
    return cached(kTheta, th_, [&] { return rho2 > 0.0 ? std::atan2(eta, xi) : 0.0; });
  }
  /// asin(rho / 4), the half middle arc of the CCC words (rho <= 4).
  double asinQuarter() const {
    return cached(kAsin, asin_, [&] { return std::asin(std::min(1.0, 0.25 * rho)); });
  }
  /// atan2(2, w), the tangent angle of the opposite-turn CSC words (rho2m4 >= 0).
  double alpha() const {
    return cached(kAlpha, alpha_, [&] { return std::atan2(2.0, w); });
  }
  /// atan2(w, -2), of the C|C_{pi/2}SC and C|C_{pi/2}SC_{pi/2}|C words (rho2m4 >= 0).
  double beta() const {
    return cached(kBeta, beta_, [&] { return std::atan2(w, -2.0); });
  }
  /// acos((2 + rho) / 4) and acos((2 - rho) / 4), the two CC|CC branches.
  double acosPlus() const {
    return cached(kAcosP, acosp_, [&] { return std::acos(0.25 * (2.0 + rho)); });
  }
  double acosMinus() const {
    return cached(kAcosM, acosm_, [&] { return std::acos(0.25 * (2.0 - rho)); });
  }
  /// u = -acos((20 - rho2) / 16) of the C|CC|C word (|(20 - rho2) / 16| <= 1) and
  /// atan2(sin u, 2 - cos u).
  double uCccc() const {
    return cached(kUc, uc_, [&] { return -std::acos((20.0 - rho2) / 16.0); });
  }
  double gamma() const {
    return cached(kGamma, gamma_,
                  [&] { return std::atan2(std::sin(uCccc()), 2.0 - (20.0 - rho2) / 16.0); });
  }

 private:
  enum : unsigned {
    kTheta = 1,
    kAsin = 2,
    kAlpha = 4,
    kBeta = 8,
    kAcosP = 16,
    kAcosM = 32,
    kGamma = 64,
    kUc = 128
  };
  template <class F>
  double cached(unsigned bit, double& slot, F f) const {
    if (!(have_ & bit)) {
      slot = f();
      have_ |= bit;
    }
    return slot;
  }
  mutable unsigned have_ = 0;
  mutable double th_ = 0.0, asin_ = 0.0, alpha_ = 0.0, beta_ = 0.0, acosp_ = 0.0, acosm_ = 0.0,
                 gamma_ = 0.0, uc_ = 0.0;
};

/// A centre difference seen in one image: the base vector, possibly with its x component
/// negated (direction pi - theta).
struct CentreView {
  const CentreDiff* d = nullptr;
  bool mirror = false;
  double rho2() const { return d->rho2; }
  double rho() const { return d->rho; }
  double rho2m4() const { return d->rho2m4; }
  double theta() const {
    return mirror ? (d->rho2 > 0.0 ? wrapPi(kPi - d->theta()) : 0.0) : d->theta();
  }
};

/// One image of the normalised goal (see the file comment) with the two centre differences
/// every formula needs, in the unit-radius start frame:
///   ll: left goal circle minus left start circle  = (x - sin phi, y - 1 + cos phi),
///   lr: right goal circle minus left start circle = (x + sin phi, y - 1 - cos phi).
struct Image {
  double phi = 0.0;
  CentreView ll, lr;
  bool flip = false, reflect = false;
};

/// The four images (identity, timeflip, reflect, timeflip+reflect) of goal (x, y, phi):
/// timeflip maps (x, y, phi) to (-x, y, -phi), which only negates the x components of ll and lr;
/// reflect maps it to (x, -y, -phi), whose ll and lr are (x + sin phi, -y - 1 + cos phi) and
/// (x - sin phi, -y - 1 - cos phi). So four vectors (and at most four atan2) serve all images.
struct Images {
  std::array<CentreDiff, 4> base;
  std::array<Image, 4> im;
  Images(double x, double y, double phi, double s, double c) {
    // 1 - cos phi without cancellation for small phi: near-straight goals need it (the
    // opposite-turn CSC words take the square root of |lr|^2 - 4, which is tiny there).
    const double omc = c > 0.0 ? s * s / (1.0 + c) : 1.0 - c;
    base[0].set(x - s, y - omc, y - omc + 2.0);    // ll, identity
    base[1].set(x + s, y - 2.0 + omc, y + omc);    // lr, identity
    base[2].set(x + s, -y - omc, -y - omc + 2.0);  // ll, reflect
    base[3].set(x - s, -y - 2.0 + omc, -y + omc);  // lr, reflect
    im[0] = {phi, {&base[0], false}, {&base[1], false}, false, false};
    im[1] = {-phi, {&base[0], true}, {&base[1], true}, true, false};
    im[2] = {-phi, {&base[2], false}, {&base[3], false}, false, true};
    im[3] = {phi, {&base[2], true}, {&base[3], true}, true, true};
  }
  Images(const Images&) = delete;  // the views point into `base`
  Images& operator=(const Images&) = delete;
};

// ---- base formulas (each returns false when the word does not exist for this goal) ---------
//
// Pruning bounds: besides the straight or fixed-arc lengths, the two free arcs t and v of every
// word are tied by the heading balance, t + v = c (mod 2pi) or t - v = c, so
// |t| + |v| >= |wrapPi(c)| before either is computed (no trigonometry).

/// L+ S+ L+ (CSC, Reeds-Shepp formula 8.1). The two left circles' centres differ by
/// u e^{it}: (u, t) = polar(ll), v = phi - t.
inline bool lpSpLp(const Image& g, const Pool& pool, std::array<double, 3>& l) {
  if (pool.hopeless(g.ll.rho() + std::abs(g.phi))) return false;  // t + v = phi
  const double t = g.ll.theta();
  l = {t, g.ll.rho(), wrapPi(g.phi - t)};
  return true;
}

/// L+ S+ R+ (CSC, formula 8.2). lr = -2i e^{it} + u e^{it}, so |lr|^2 = u^2 + 4 and
/// arg lr = t - atan2(2, u); v = t - phi.
inline bool lpSpRp(const Image& g, const Pool& pool, std::array<double, 3>& l) {
  if (g.lr.rho2m4() < 0.0) return false;
  const double u = g.lr.d->w;
  if (pool.hopeless(u + std::abs(g.phi))) return false;  // t - v = phi
  const double t = wrapPi(g.lr.theta() + g.lr.d->alpha());
  l = {t, u, wrapPi(t - g.phi)};
  return true;
}

/// L+ R- L (C|C|C and C|CC, formulas 8.3 / 8.4). ll = -2i e^{it} + 2i e^{i(t-u)} =
/// 4 sin(u/2) e^{i(t - u/2)}, so |ll| = 4 |sin(u/2)| and with u in [-pi, 0]:
/// u = -2 asin(|ll|/4), t = arg ll + u/2 + pi, v = phi - t + u (either sign).
inline bool lpRmL(const Image& g, const Pool& pool, std::array<double, 3>& l) {
  if (g.ll.rho() > 4.0 || pool.hopeless(0.5 * g.ll.rho())) return false;  // |u| >= |ll| / 2
  const double u = -2.0 * g.ll.d->asinQuarter();
  const double t = wrapPi(g.ll.theta() + 0.5 * u + kPi);
  l = {t, u, wrapPi(g.phi - t + u)};
  return true;
}

/// L+ R+ L+ with the middle arc in [0, pi]: not in the paper's sufficient family, but a goal a
/// rounding error off the straight line a few 1e-7 radii ahead has it as the only short exact
/// answer (the paper's words reach it only in the limit). Same centre equation as lpRmL with
/// ll = 4 sin(u/2) e^{i(t - u/2)}, u = 2 asin(|ll|/4), t = arg ll + u/2, v = phi - t + u.
inline bool lpRpLp(const Image& g, const Pool& pool, std::array<double, 3>& l) {
  if (g.ll.rho() > 4.0 || pool.hopeless(0.5 * g.ll.rho())) return false;
  const double u = 2.0 * g.ll.d->asinQuarter();
  const double t = wrapPi(g.ll.theta() + 0.5 * u);
  l = {t, u, wrapPi(g.phi - t + u)};
  return true;
}

/// L+ R+ L- R- (CC_u|C_uC, formula 8.7), lengths (t, u, -u, v).
/// lr = -2i e^{it}(1 - e^{-iu} + e^{-2iu}) = 2 (2 cos u - 1) e^{i(t - u - pi/2)}.
/// Both branches of |lr| = 2 |2 cos u - 1| are tried (cos u = (2 + |lr|)/4 is the paper's;
/// (2 - |lr|)/4 only adds candidates, each exact by construction). v = t - 2u - phi.
inline int lpRupLumRm(const Image& g, const Pool& pool, std::array<std::array<double, 4>, 2>& out) {
  if (g.lr.rho() > 6.0) return 0;
  int n = 0;
  for (int branch = 0; branch < 2; ++branch) {
    const double cu = branch == 0 ? 0.25 * (2.0 + g.lr.rho()) : 0.25 * (2.0 - g.lr.rho());
    if (cu > 1.0 || cu < -1.0) continue;
    const double u = branch == 0 ? g.lr.d->acosPlus() : g.lr.d->acosMinus();
    if (pool.hopeless(2.0 * u + std::abs(wrapPi(g.phi + 2.0 * u)))) continue;  // t - v = phi + 2u
    const double t = wrapPi(g.lr.theta() + u + (branch == 0 ? kHalfPi : -kHalfPi));
    out[static_cast<std::size_t>(n++)] = {t, u, -u, wrapPi(t - 2.0 * u - g.phi)};
  }
  return n;
}

/// L+ R- L- R+ (C|C_uC_u|C, formula 8.8), lengths (t, u, u, v) with u <= 0.
/// lr = -2i e^{it}(2 - e^{-iu}), so |lr|^2 = 4 (5 - 4 cos u) and
/// arg lr = t - pi/2 + atan2(sin u, 2 - cos u); v = t - phi.
inline bool lpRumLumRp(const Image& g, const Pool& pool, std::array<double, 4>& l) {
  const double cu = (20.0 - g.lr.rho2()) / 16.0;
  if (cu > 1.0 || cu < -1.0) return false;
  const double u = g.lr.d->uCccc();
  if (pool.hopeless(-2.0 * u + std::abs(g.phi))) return false;  // t - v = phi
  const double t = wrapPi(g.lr.theta() + kHalfPi - g.lr.d->gamma());
  l = {t, u, u, wrapPi(t - g.phi)};
  return true;
}

/// L+ R-_{pi/2} S- L- (C|C_{pi/2}SC, formula 8.9), lengths (t, -pi/2, u, v). After the right
/// arc the heading is t + pi/2; ll = e^{it}(-2 + i (u - 2)), so u = 2 - sqrt(|ll|^2 - 4) and
/// t = arg ll - atan2(u - 2, -2); v = phi - t - pi/2.
inline bool lpRmSmLm(const Image& g, const Pool& pool, std::array<double, 4>& l) {
  if (g.ll.rho2m4() < 0.0) return false;
  const double w = g.ll.d->w;
  if (pool.hopeless(kHalfPi + std::abs(2.0 - w) + std::abs(wrapPi(g.phi - kHalfPi))))
    return false;  // t + v
  const double t = wrapPi(g.ll.theta() + g.ll.d->beta());
  l = {t, -kHalfPi, 2.0 - w, wrapPi(g.phi - t - kHalfPi)};
  return true;
}

/// L+ R-_{pi/2} S- R- (C|C_{pi/2}SC, formula 8.10), lengths (t, -pi/2, u, v).
/// lr = e^{it} i (u - 2) = (2 - u) e^{i(t - pi/2)}, so u = 2 - |lr|, t = arg lr + pi/2,
/// v = t + pi/2 - phi.
inline bool lpRmSmRm(const Image& g, const Pool& pool, std::array<double, 4>& l) {
  if (g.lr.rho() < 2.0 ||
      pool.hopeless(kHalfPi + g.lr.rho() - 2.0 + std::abs(wrapPi(g.phi - kHalfPi))))
    return false;  // t - v = phi - pi/2
  const double t = wrapPi(g.lr.theta() + kHalfPi);
  l = {t, -kHalfPi, 2.0 - g.lr.rho(), wrapPi(t + kHalfPi - g.phi)};
  return true;
}

/// L+ R-_{pi/2} S- L-_{pi/2} R+ (C|C_{pi/2}SC_{pi/2}|C, formula 8.11), lengths
/// (t, -pi/2, u, -pi/2, v). lr = e^{it}(-2 + i (u - 4)), so u = 4 - sqrt(|lr|^2 - 4),
/// t = arg lr - atan2(u - 4, -2), v = t - phi.
inline bool lpRmSLmRp(const Image& g, const Pool& pool, std::array<double, 5>& l) {
  if (g.lr.rho2m4() < 0.0) return false;
  const double w = g.lr.d->w;
  if (pool.hopeless(kPi + std::abs(4.0 - w) + std::abs(g.phi))) return false;  // t - v = phi
  const double t = wrapPi(g.lr.theta() + g.lr.d->beta());
  l = {t, -kHalfPi, 4.0 - w, -kHalfPi, wrapPi(t - g.phi)};
  return true;
}

/// Normalised goal: b in a's frame, lengths in radii.
struct Goal {
  double x, y, phi, s, c;
};

/// Backwards image (Reeds-Shepp 1990, section 8): the reversed word reaches this goal.
inline Goal backwards(const Goal& g) {
  return {g.x * g.c + g.y * g.s, g.x * g.s - g.y * g.c, g.phi, g.s, g.c};
}

/// Evaluates every Reeds-Shepp family for the normalised goal: the cheap CSC words first, so
/// that their length prunes the others before their trigonometry.
void reedsSheppCandidates(const Goal& goal, Pool& pool) {
  using P3 = std::array<std::int8_t, 3>;
  using P4 = std::array<std::int8_t, 4>;
  using P5 = std::array<std::int8_t, 5>;
  static constexpr P3 kLSL{kL, kS, kL}, kLSR{kL, kS, kR}, kLRL{kL, kR, kL};
  static constexpr P4 kLRLR{kL, kR, kL, kR}, kLRSL{kL, kR, kS, kL}, kLRSR{kL, kR, kS, kR};
  static constexpr P5 kLRSLR{kL, kR, kS, kL, kR};
  // Sign of each length in the family (+1 forward, -1 backward, 0 either).
  static constexpr P3 kPPP{1, 1, 1}, kPMA{1, -1, 0};
  static constexpr P4 kPPMM{1, 1, -1, -1}, kPMMP{1, -1, -1, 1}, kPMMM{1, -1, -1, -1};
  static constexpr P5 kPMMMP{1, -1, -1, -1, 1};

  std::array<double, 3> l3{};
  std::array<double, 4> l4{};
  std::array<double, 5> l5{};
  std::array<std::array<double, 4>, 2> l4x2{};
  const Images direct(goal.x, goal.y, goal.phi, goal.s, goal.c);
  for (const Image& im : direct.im) {
    if (lpSpLp(im, pool, l3)) pool.addChecked(kLSL, l3, kPPP, im.flip, im.reflect, false);
    if (lpSpRp(im, pool, l3)) pool.addChecked(kLSR, l3, kPPP, im.flip, im.reflect, false);
  }
  for (const Image& im : direct.im) {
    const bool f = im.flip, r = im.reflect;
    if (lpRmL(im, pool, l3)) pool.addChecked(kLRL, l3, kPMA, f, r, false);
    if (lpRpLp(im, pool, l3)) pool.addChecked(kLRL, l3, kPPP, f, r, false);
    const int n = lpRupLumRm(im, pool, l4x2);
    for (int k = 0; k < n; ++k)
      pool.addChecked(kLRLR, l4x2[static_cast<std::size_t>(k)], kPPMM, f, r, false);
    if (lpRumLumRp(im, pool, l4)) pool.addChecked(kLRLR, l4, kPMMP, f, r, false);
    if (lpRmSmLm(im, pool, l4)) pool.addChecked(kLRSL, l4, kPMMM, f, r, false);
    if (lpRmSmRm(im, pool, l4)) pool.addChecked(kLRSR, l4, kPMMM, f, r, false);
    if (lpRmSLmRp(im, pool, l5)) pool.addChecked(kLRSLR, l5, kPMMMP, f, r, false);
  }
  // Backwards images: CC|C from C|CC and CSC_{pi/2}|C from C|C_{pi/2}SC (the other families are
  // closed under reversal up to timeflip/reflect).
  const Goal bk = backwards(goal);
  const Images back(bk.x, bk.y, bk.phi, bk.s, bk.c);
  for (const Image& im : back.im) {
    const bool f = im.flip, r = im.reflect;
    if (lpRmL(im, pool, l3)) pool.addChecked(kLRL, l3, kPMA, f, r, true);
    if (lpRmSmLm(im, pool, l4)) pool.addChecked(kLRSL, l4, kPMMM, f, r, true);
    if (lpRmSmRm(im, pool, l4)) pool.addChecked(kLRSR, l4, kPMMM, f, r, true);
  }
}

// ---- Dubins (forward only; Dubins 1957), lengths in [0, 2pi) for the arcs ------------------

/// L S L: same centre geometry as lpSpLp, arcs taken forward in [0, 2pi).
inline bool dubinsLSL(const Image& g, std::array<double, 3>& l) {
  const double t = wrapTwoPi(g.ll.theta());
  l = {t, g.ll.rho(), wrapTwoPi(g.phi - t)};
  return true;
}

/// L S R: same geometry as lpSpRp.
inline bool dubinsLSR(const Image& g, std::array<double, 3>& l) {
  if (g.lr.rho2m4() < 0.0) return false;
  const double u = g.lr.d->w;
  const double t = wrapTwoPi(g.lr.theta() + g.lr.d->alpha());
  l = {t, u, wrapTwoPi(t - g.phi)};
  return true;
}

/// L R L with the middle arc forward: ll = 4 sin(u/2) e^{i(t - u/2)} with u in (0, 2pi); both
/// u = 2 asin(|ll|/4) and 2pi minus it are candidates.
inline int dubinsLRL(const Image& g, std::array<std::array<double, 3>, 2>& out) {
  if (g.ll.rho() > 4.0) return 0;
  const double u0 = 2.0 * g.ll.d->asinQuarter();
  int n = 0;
  for (const double u : {u0, kTwoPi - u0}) {
    const double t = wrapTwoPi(g.ll.theta() + 0.5 * u);
    out[static_cast<std::size_t>(n++)] = {t, u, wrapTwoPi(g.phi - t + u)};
  }
  return n;
}

/// Adds a Dubins word; an arc within kSlack below 2pi may be the rounding noise of a zero arc
/// (a straight drive giving atan2(-1e-17, x)), so it is also tried as 0, and so is an arc
/// shorter than kSlack (the self-check decides).
void dubinsAdd(Pool& pool, const std::array<std::int8_t, 3>& pattern,
               const std::array<double, 3>& l, bool flip, bool reflect) {
  int near_full = 0;  // also tiny arcs: snapped to 0 as in Pool::addChecked
  for (std::size_t i = 0; i < 3; ++i)
    if (pattern[i] != kS && (l[i] > kTwoPi - kSlack || (l[i] > 0.0 && l[i] <= kSlack)))
      near_full |= 1 << i;
  for (int mask = 0; mask < 8; ++mask) {
    if ((mask & near_full) != mask) continue;
    std::array<double, 3> v = l;
    for (std::size_t i = 0; i < 3; ++i)
      if (mask & (1 << i)) v[i] = 0.0;
    pool.add(pattern, v, flip, reflect, false, mask == 0);
  }
}

void dubinsCandidates(const Goal& goal, bool backward, Pool& pool) {
  static constexpr std::array<std::int8_t, 3> kLSL{kL, kS, kL};
  static constexpr std::array<std::int8_t, 3> kLSR{kL, kS, kR};
  static constexpr std::array<std::int8_t, 3> kLRL{kL, kR, kL};
  // Backward Dubins = forward Dubins to the timeflipped goal with negated lengths.
  const Images im(goal.x, goal.y, goal.phi, goal.s, goal.c);
  std::array<double, 3> l3{};
  std::array<std::array<double, 3>, 2> l3x2{};
  for (const int k : backward ? std::array<int, 2>{1, 3} : std::array<int, 2>{0, 2}) {
    const Image& m = im.im[static_cast<std::size_t>(k)];
    if (dubinsLSL(m, l3)) dubinsAdd(pool, kLSL, l3, m.flip, m.reflect);  // LSL, RSR
    if (dubinsLSR(m, l3)) dubinsAdd(pool, kLSR, l3, m.flip, m.reflect);  // LSR, RSL
    const int n = dubinsLRL(m, l3x2);                                    // LRL, RLR
    for (int j = 0; j < n; ++j)
      dubinsAdd(pool, kLRL, l3x2[static_cast<std::size_t>(j)], m.flip, m.reflect);
  }
}

// ---- exact integration --------------------------------------------------------------------

/// Unnormalised pose used while integrating (the yaw is normalised only on output so that a
/// chain of pieces accumulates no wrap-around rounding).
struct RawPose {
  double x, y, yaw;
};

/// Drives signed distance `ds` [m] (gear sign times distance) with steer k on radius r.
/// Closed form: the chord of an arc of signed curvature k/r and signed length ds has length
/// 2 r sin(ds / 2r) and direction yaw + dyaw/2 (well conditioned also for tiny arcs).
inline RawPose drive(const RawPose& p, int k, double ds, double r) {
  if (k == 0) return {p.x + ds * std::cos(p.yaw), p.y + ds * std::sin(p.yaw), p.yaw};
  const double dyaw = k * ds / r;
  const double chord = 2.0 * r * std::sin(0.5 * ds / r);
  const double dir = p.yaw + 0.5 * dyaw;
  return {p.x + chord * std::cos(dir), p.y + chord * std::sin(dir), p.yaw + dyaw};
}

inline double signedLength(const PathPiece& pc) { return sign(pc.gear) * pc.length; }

inline Pose2 toPose(const RawPose& p) { return {p.x, p.y, normalizeAngle(p.yaw)}; }

/// Converts a normalised word into metric pieces: drops rounding-noise pieces and merges
/// neighbours of equal steer and gear (e.g. L S(0) L -> L).
int toPieces(const Word& w, double radius, std::array<PathPiece, kMaxPieces>& out) {
  int n = 0;
  for (int i = 0; i < w.n; ++i) {
    const double l = w.len[static_cast<std::size_t>(i)];
    if (std::abs(l) <= kZero) continue;
    const Steer st = static_cast<Steer>(w.steer[static_cast<std::size_t>(i)]);
    const Gear gear = l > 0.0 ? Gear::Forward : Gear::Backward;
    if (n > 0 && out[static_cast<std::size_t>(n - 1)].steer == st &&
        out[static_cast<std::size_t>(n - 1)].gear == gear) {
      out[static_cast<std::size_t>(n - 1)].length += std::abs(l) * radius;
    } else {
      out[static_cast<std::size_t>(n++)] = PathPiece{st, gear, std::abs(l) * radius};
    }
  }
  return n;
}

RawPose endOf(const Pose2& start, double radius, const PathPiece* pieces, int n) {
  RawPose p{start.x, start.y, start.yaw};
  for (int i = 0; i < n; ++i)
    p = drive(p, static_cast<int>(pieces[i].steer), signedLength(pieces[i]), radius);
  return p;
}

bool better(const Word& a, const Word& b) {
  if (a.total < b.total - kTie) return true;
  if (a.total > b.total + kTie) return false;
  if (a.cusps != b.cusps) return a.cusps < b.cusps;
  if (a.pieces != b.pieces) return a.pieces < b.pieces;
  return a.total < b.total;
}

bool validInput(const Pose2& a, const Pose2& b, double radius) {
  return std::isfinite(radius) && radius > 0.0 && std::isfinite(a.x) && std::isfinite(a.y) &&
         std::isfinite(a.yaw) && std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.yaw);
}

Goal normalisedGoal(const Pose2& a, const Pose2& b, double radius) {
  const double dx = b.x - a.x;
  const double dy = b.y - a.y;
  const double ca = std::cos(a.yaw);
  const double sa = std::sin(a.yaw);
  Goal g{};
  g.x = (ca * dx + sa * dy) / radius;
  g.y = (-sa * dx + ca * dy) / radius;
  g.phi = normalizeAngle(b.yaw - a.yaw);
  g.s = std::sin(g.phi);
  g.c = std::cos(g.phi);
  return g;
}

/// Picks the best candidate whose exact integration lands on b (the self-check guards the
/// closed-form solutions against rounding in near-degenerate configurations); if none does,
/// the one that lands nearest when `fallback_ok`, otherwise nullopt.
std::optional<CurvePath> select(Pool& pool, const Pose2& a, const Pose2& b, double radius,
                                bool fallback_ok) {
  CurvePath path;
  path.start = Pose2{a.x, a.y, a.yaw};
  path.radius = radius;
  int fallback = -1;
  double fallback_err = std::numeric_limits<double>::infinity();
  std::array<PathPiece, kMaxPieces> pieces{};
  for (int round = 0; round < pool.count; ++round) {
    int best = -1;
    for (int i = 0; i < pool.count; ++i) {
      if (pool.words[static_cast<std::size_t>(i)].rejected) continue;
      if (best < 0 || better(pool.words[static_cast<std::size_t>(i)],
                             pool.words[static_cast<std::size_t>(best)]))
        best = i;
    }
    if (best < 0) break;
    const int n = toPieces(pool.words[static_cast<std::size_t>(best)], radius, pieces);
    const RawPose e = endOf(path.start, radius, pieces.data(), n);
    const double err =
        std::max(std::hypot(e.x - b.x, e.y - b.y), std::abs(normalizeAngle(e.yaw - b.yaw)));
    if (err <= kEndTol) {
      path.pieces.assign(pieces.begin(), pieces.begin() + n);
      return path;
    }
    if (err < fallback_err) {
      fallback_err = err;
      fallback = best;
    }
    pool.words[static_cast<std::size_t>(best)].rejected = true;
  }
  if (fallback >= 0 && fallback_ok) {
    const int n = toPieces(pool.words[static_cast<std::size_t>(fallback)], radius, pieces);
    path.pieces.assign(pieces.begin(), pieces.begin() + n);
    return path;
  }
  return std::nullopt;  // unreachable for valid input: LSL (Reeds-Shepp or Dubins) always exists
}

}  // namespace

// ---- CurvePath ----------------------------------------------------------------------------

double CurvePath::length() const {
  double s = 0.0;
  for (const PathPiece& p : pieces) s += p.length;
  return s;
}

int CurvePath::cusps() const {
  int n = 0;
  for (std::size_t i = 1; i < pieces.size(); ++i)
    if (pieces[i].gear != pieces[i - 1].gear) ++n;
  return n;
}

Pose2 CurvePath::poseAt(double s) const {
  RawPose p{start.x, start.y, start.yaw};
  if (!(s > 0.0)) return toPose(p);  // also NaN -> start
  if (s >= length())
    return toPose(endOf(start, radius, pieces.data(), static_cast<int>(pieces.size())));
  for (const PathPiece& pc : pieces) {
    if (s < pc.length) {
      return toPose(drive(p, static_cast<int>(pc.steer), sign(pc.gear) * s, radius));
    }
    // Whole piece: the same expression as endOf, so piece ends agree bit for bit with the
    // self-check in shortestReedsShepp and with toSegments.
    p = drive(p, static_cast<int>(pc.steer), signedLength(pc), radius);
    s -= pc.length;
  }
  return toPose(p);
}

Gear CurvePath::gearAt(double s) const {
  if (pieces.empty()) return Gear::Forward;
  for (const PathPiece& pc : pieces) {
    if (!(s > pc.length)) return pc.gear;  // s on the boundary belongs to the earlier piece
    s -= pc.length;
  }
  return pieces.back().gear;
}

std::vector<PathSegment> CurvePath::toSegments(double spacing) const {
  std::vector<PathSegment> segments;
  if (pieces.empty()) return segments;
  // A non-positive or NaN spacing gives the piece boundaries only; a tiny one is raised so that
  // the whole path gets at most 1e5 steps (bounded memory for any input: 2 km at 2 cm).
  const double total = length();
  double step =
      std::isfinite(spacing) && spacing > 0.0 ? spacing : std::numeric_limits<double>::infinity();
  step = std::max(step, total * 1e-5);
  RawPose p{start.x, start.y, start.yaw};
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const PathPiece& pc = pieces[i];
    if (segments.empty() || segments.back().direction != pc.gear) {
      PathSegment seg;
      seg.direction = pc.gear;
      // The cusp pose: the same value that ended the previous segment.
      seg.waypoints.push_back(toPose(p));
      segments.push_back(std::move(seg));
    }
    std::vector<Pose2>& wp = segments.back().waypoints;
    const double steps = std::isfinite(step) ? std::ceil(pc.length / step) : 1.0;
    const int n = std::max(1, static_cast<int>(steps));
    const double ds = sign(pc.gear) * pc.length;
    // Intermediate waypoints from the piece start (no drift along the piece); the piece end
    // exactly as poseAt computes it.
    for (int k = 1; k < n; ++k)
      wp.push_back(toPose(drive(p, static_cast<int>(pc.steer), ds * k / n, radius)));
    p = drive(p, static_cast<int>(pc.steer), ds, radius);
    wp.push_back(toPose(p));
  }
  return segments;
}

// ---- public queries -----------------------------------------------------------------------

std::optional<CurvePath> shortestReedsShepp(const Pose2& a, const Pose2& b, double radius) {
  if (!validInput(a, b, radius)) return std::nullopt;
  const Goal g = normalisedGoal(a, b, radius);
  Pool pool;
  reedsSheppCandidates(g, pool);
  if (auto p = select(pool, a, b, radius, false)) return p;
  // No candidate passed the self-check: one the pruning skipped may, so try them all.
  Pool all;
  all.prune = false;
  reedsSheppCandidates(g, all);
  return select(all, a, b, radius, true);
}

namespace {
// The same pieces: steering, gear and length (to 1e-9 m).
bool samePieces(const PathPiece* a, std::size_t n, const std::vector<PathPiece>& b) {
  if (n != b.size()) return false;
  for (std::size_t k = 0; k < n; ++k)
    if (a[k].steer != b[k].steer || a[k].gear != b[k].gear ||
        std::abs(a[k].length - b[k].length) > 1e-9)
      return false;
  return true;
}
}  // namespace

std::vector<CurvePath> reedsSheppPaths(const Pose2& a, const Pose2& b, double radius,
                                       std::size_t max_paths) {
  std::vector<CurvePath> out;
  if (!validInput(a, b, radius) || max_paths == 0) return out;
  Pool pool;
  pool.prune = false;  // every family: the caller wants the runners-up too
  reedsSheppCandidates(normalisedGoal(a, b, radius), pool);
  while (out.size() < max_paths) {
    std::optional<CurvePath> p = select(pool, a, b, radius, false);  // rejects what it skips
    if (!p) break;
    // Mark the returned word too, so the next round yields the next one.
    for (int i = 0; i < pool.count; ++i) {
      Word& w = pool.words[static_cast<std::size_t>(i)];
      if (w.rejected) continue;
      std::array<PathPiece, kMaxPieces> pieces{};
      const int n = toPieces(w, radius, pieces);
      if (samePieces(pieces.data(), static_cast<std::size_t>(n), p->pieces)) w.rejected = true;
    }
    // The same path may come from two symmetric families: keep it once.
    bool dup = false;
    for (const CurvePath& q : out)
      dup = dup || samePieces(q.pieces.data(), q.pieces.size(), p->pieces);
    if (!dup) out.push_back(std::move(*p));
  }
  return out;
}

std::optional<CurvePath> shortestDubins(const Pose2& a, const Pose2& b, double radius, Gear gear) {
  if (!validInput(a, b, radius)) return std::nullopt;
  Pool pool;
  dubinsCandidates(normalisedGoal(a, b, radius), gear == Gear::Backward, pool);
  return select(pool, a, b, radius, true);
}

}  // namespace sitenav
