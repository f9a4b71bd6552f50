#pragma once
// The numbers of a VisemeModel laid out as Ceres parameter blocks, with the bounds that
// keep them meaningful. One block per (viseme, parameter), per closure pair, per
// parameter's silence, the silence α anchor, and the exponent c:
//
//   viseme  (5): α, φ_before, φ_after, offset_ms, target
//   closure (2): C, window_ms W
//   silence (6): T_0, φ_L, l (ms), α_R, φ_R, r (ms)
//   anchor  (1): α_L — a block of its own so that holding it constant fixes the scale
//                gauge of α when every other α is free (SPEC §1)
//   c       (1)
//
// α is stored as itself (the model code takes log α) and kept positive by a lower bound.
// Each decay rate θ is stored as φ = θ · τ_ref^c, the fall of log-dominance at τ_ref =
// 100 ms (DecayAtReference): the model is unchanged (θ·|τ|^c = φ·(|τ|/τ_ref)^c), but c
// then bends the curves without rescaling every decay at once, which turns the long
// curved valley of (c, all θ) into a nearly straight one that the solvers can follow.
// Block addresses are stable for the life of the object.
//
//   dvm::fit::ModelBlocks blocks(dvm::model::DefaultModel());
//   double* a_width = blocks.Viseme("a", 0);
//   ... solve ...
//   dvm::model::VisemeModel learned = blocks.ToModel();

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "model/viseme_model.h"

namespace dvm::fit {

inline constexpr int kVisemeBlockSize = 5;
inline constexpr int kClosureBlockSize = 2;
inline constexpr int kSilenceBlockSize = 6;

enum VisemeIndex { kAlpha = 0, kDecayBefore = 1, kDecayAfter = 2, kOffset = 3, kTarget = 4 };
enum ClosureIndex { kRatio = 0, kWindow = 1 };
enum SilenceIndex {
  kSilenceTarget = 0,
  kLeftDecay = 1,
  kLeftOffset = 2,
  kRightAlpha = 3,
  kRightDecay = 4,
  kRightOffset = 5
};

inline constexpr double kDecayReferenceMs = 100.0;

// θ ↔ φ for exponent c.
double DecayAtReference(double theta, double c);
double ThetaFromDecay(double decay, double c);

// Per-coordinate bounds of one block (±infinity where none).
struct BlockBounds {
  std::vector<double> lower;
  std::vector<double> upper;
};
// Targets are bounded to [target_lower, target_upper] (MW0).
BlockBounds VisemeBounds(double target_lower, double target_upper);
BlockBounds ClosureBounds();
BlockBounds SilenceBounds();
BlockBounds AnchorBounds();
BlockBounds ExponentBounds();

class ModelBlocks {
 public:
  // Copies the numbers of `model`, which must be valid.
  explicit ModelBlocks(const model::VisemeModel& model);
  ModelBlocks(const ModelBlocks&) = delete;
  ModelBlocks& operator=(const ModelBlocks&) = delete;

  const std::vector<std::string>& parameters() const { return base_.parameters; }
  bool HasViseme(const std::string& viseme) const { return visemes_.count(viseme) != 0; }

  double* Viseme(const std::string& viseme, size_t parameter);  // throws for an unknown viseme
  double* Closure(const std::string& viseme, size_t parameter);  // nullptr without a rule
  double* Silence(size_t parameter);
  double* SilenceAnchor(size_t parameter);
  double* ExponentC() { return &exponent_c_; }

  // The numbers of the model the blocks were made from, laid out as the blocks (the
  // anchors of the fitter's weak priors).
  const double* StartViseme(const std::string& viseme, size_t parameter) const;
  const double* StartClosure(const std::string& viseme, size_t parameter) const;  // or nullptr
  const double* StartSilence(size_t parameter) const;

  // α of the model the blocks were made from.
  double StartAlpha(const std::string& viseme, size_t parameter) const;
  double StartRightAlpha(size_t parameter) const;
  double StartLeftAlpha(size_t parameter) const;

  // The model the blocks were made from, with the current numbers written back.
  model::VisemeModel ToModel() const;

 private:
  model::VisemeModel base_;
  std::map<std::string, std::vector<std::array<double, kVisemeBlockSize>>> visemes_;
  std::map<std::pair<std::string, size_t>, std::array<double, kClosureBlockSize>> closure_;
  std::vector<std::array<double, kSilenceBlockSize>> silence_;
  std::vector<double> anchor_;
  double exponent_c_ = 1.0;
  // Copies of the blocks as made.
  std::map<std::string, std::vector<std::array<double, kVisemeBlockSize>>> start_visemes_;
  std::map<std::pair<std::string, size_t>, std::array<double, kClosureBlockSize>> start_closure_;
  std::vector<std::array<double, kSilenceBlockSize>> start_silence_;
};

}  // namespace dvm::fit
