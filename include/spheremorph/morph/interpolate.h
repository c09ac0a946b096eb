// interpolate.h: in-between shapes of a merged mesh, P(t) for t in [0, 1].
//
// An Interpolator is built once from a merged mesh and then evaluated at any t; P(0) is PA and
// P(1) is PB exactly. `LinearInterpolator` is the paper's scheme, P(t) = (1 - t)·PA + t·PB (§4);
// better-than-linear schemes implement the same interface.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "spheremorph/core/names.h"
#include "spheremorph/core/scale_frame.h"
#include "spheremorph/overlay/merged_mesh.h"

namespace spheremorph {

class Interpolator {
 public:
  virtual ~Interpolator() = default;
  /// The name a report and the CLI use, e.g. "linear". Never throws.
  virtual std::string name() const = 0;
  /// Positions at t, #V × 3 (one row per merged vertex).
  /// \pre 0 <= t <= 1.
  /// \throw Error(InvalidArgument) unless 0 <= t <= 1 (NaN included).
  virtual Eigen::MatrixX3d positions(double t) const = 0;
};

class LinearInterpolator final : public Interpolator {
 public:
  /// Owns copies of the two ends (`merged.PA`, `merged.PB`, #V × 3 each), so it may outlive
  /// `merged`. \pre `merged.PA` and `merged.PB` have the same #V.
  /// \throw Error(InvalidArgument) when PA and PB do not have the same rows.
  explicit LinearInterpolator(const MergedMesh& merged);
  /// The same from the two ends directly (moved in). \pre PA and PB are #V × 3 (the same #V).
  /// \throw Error(InvalidArgument) when their rows differ.
  LinearInterpolator(Eigen::MatrixX3d PA, Eigen::MatrixX3d PB);
  /// "linear". Never throws.
  std::string name() const override { return "linear"; }
  /// (1 − t)·PA + t·PB; exactly PA at t = 0 and PB at t = 1.
  /// \pre 0 <= t <= 1.
  /// \throw Error(InvalidArgument) unless 0 <= t <= 1 (NaN included).
  Eigen::MatrixX3d positions(double t) const override;

 private:
  Eigen::MatrixX3d PA_, PB_;
};

/// An interpolator that ran in a power-of-two frame (core/scale_frame.h), with its positions
/// scaled back to the input's units: exact, so P(0) and P(1) are still the ends to the bit.
class RescaledInterpolator final : public Interpolator {
 public:
  /// `inner` must outlive this. Never throws.
  RescaledInterpolator(const Interpolator& inner, ScaleFrame frame)
      : inner_(inner), frame_(frame) {}
  /// The inner one's name. Never throws.
  std::string name() const override { return inner_.name(); }
  /// inner.positions(t) times 2^frame.exponent.
  /// \throw as the inner interpolator.
  Eigen::MatrixX3d positions(double t) const override {
    Eigen::MatrixX3d P = inner_.positions(t);
    scale_back(P, frame_);
    return P;
  }

 private:
  const Interpolator& inner_;
  ScaleFrame frame_;
};

/// The interpolations `morph --interpolation` offers: the paper's linear blend, and the
/// rotation-aware one of interpolate_arap.h.
enum class InterpolationMode { Linear, Arap };
inline constexpr auto kInterpolationNames = make_name_table<InterpolationMode>({
    {InterpolationMode::Linear, "linear"},
    {InterpolationMode::Arap, "arap"},
});
inline const char* interpolation_name(InterpolationMode mode) {
  return kInterpolationNames.name(mode);
}

/// The interpolator of `mode` for the merged mesh (its own copies of what it needs).
/// \throw Error as the interpolator's constructor.
std::unique_ptr<Interpolator> make_interpolator(InterpolationMode mode, const MergedMesh& merged);

/// \throw Error(InvalidArgument) unless 0 <= t <= 1 (NaN included): what every Interpolator's
/// positions(t) checks first.
void check_frame_time(double t);

/// Evenly spaced times: t_i = i / (n - 1), so 0 and 1 are included (n >= 2; n = 1 gives {0}).
/// \pre n >= 1.
/// \throw Error(InvalidArgument) for n < 1.
std::vector<double> frame_times(int n);

}  // namespace spheremorph
