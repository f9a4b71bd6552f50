#include "fit/model_blocks.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dvm::fit {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Positive quantities stay at least this far from zero, so that log α and the decay
// rates never degenerate.
constexpr double kMinAlpha = 1e-4;
constexpr double kMaxAlpha = 1e4;
constexpr double kMinDecay = 1e-4;  // nats at 100 ms
// A dominance peak more than this far from its acoustic centre would belong to another
// phone; the bound keeps a poor start from wandering off.
constexpr double kMaxPeakOffsetMs = 250.0;
constexpr double kMaxSilenceOffsetMs = 400.0;

}  // namespace

double DecayAtReference(double theta, double c) { return theta * std::pow(kDecayReferenceMs, c); }
double ThetaFromDecay(double decay, double c) { return decay * std::pow(kDecayReferenceMs, -c); }

BlockBounds VisemeBounds(double target_lower, double target_upper) {
  return {{kMinAlpha, kMinDecay, kMinDecay, -kMaxPeakOffsetMs, target_lower},
          {kMaxAlpha, kInf, kInf, kMaxPeakOffsetMs, target_upper}};
}
// C is a ratio over all other terms (> 20 in the paper); W a window of a few tens of ms.
BlockBounds ClosureBounds() { return {{1.0, 5.0}, {1000.0, 200.0}}; }
BlockBounds SilenceBounds() {
  return {{-kInf, kMinDecay, -kMaxSilenceOffsetMs, kMinAlpha, kMinDecay, -kMaxSilenceOffsetMs},
          {kInf, kInf, kMaxSilenceOffsetMs, kMaxAlpha, kInf, kMaxSilenceOffsetMs}};
}
BlockBounds AnchorBounds() { return {{kMinAlpha}, {kMaxAlpha}}; }
// c far from 1 makes θ meaningless across durations; these bounds are generous.
BlockBounds ExponentBounds() { return {{0.3}, {3.0}}; }

ModelBlocks::ModelBlocks(const model::VisemeModel& model) : base_(model) {
  std::string why;
  if (!model.IsValid(&why)) throw std::invalid_argument("invalid start model: " + why);
  const size_t n = model.parameters.size();
  exponent_c_ = model.exponent_c;
  for (const auto& [name, entry] : model.visemes) {
    auto& blocks = visemes_[name];
    blocks.resize(n);
    for (size_t p = 0; p < n; ++p) {
      const model::Dominance& d = entry.parameters.at(model.parameters[p]);
      blocks[p] = {d.alpha, DecayAtReference(d.theta_before, exponent_c_),
                   DecayAtReference(d.theta_after, exponent_c_), d.offset_ms, d.target};
    }
  }
  for (const model::ClosureRule& rule : model.closure) {
    const auto p = static_cast<size_t>(model.ParameterIndex(rule.parameter));
    closure_[{rule.viseme, p}] = {rule.ratio, rule.window_ms};
  }
  silence_.resize(n);
  anchor_.resize(n);
  for (size_t p = 0; p < n; ++p) {
    const model::Silence& s = model.silence.at(model.parameters[p]);
    silence_[p] = {s.target, DecayAtReference(s.left.theta, exponent_c_), s.left.offset_ms,
                   s.right.alpha, DecayAtReference(s.right.theta, exponent_c_), s.right.offset_ms};
    anchor_[p] = s.left.alpha;
  }
  start_visemes_ = visemes_;
  start_closure_ = closure_;
  start_silence_ = silence_;
}

const double* ModelBlocks::StartViseme(const std::string& viseme, size_t parameter) const {
  auto it = start_visemes_.find(viseme);
  if (it == start_visemes_.end()) {
    throw std::invalid_argument("viseme '" + viseme + "' is not in the model");
  }
  return it->second.at(parameter).data();
}

const double* ModelBlocks::StartClosure(const std::string& viseme, size_t parameter) const {
  auto it = start_closure_.find({viseme, parameter});
  return it == start_closure_.end() ? nullptr : it->second.data();
}

const double* ModelBlocks::StartSilence(size_t parameter) const {
  return start_silence_.at(parameter).data();
}

double* ModelBlocks::Viseme(const std::string& viseme, size_t parameter) {
  auto it = visemes_.find(viseme);
  if (it == visemes_.end()) {
    throw std::invalid_argument("viseme '" + viseme + "' is not in the model");
  }
  return it->second.at(parameter).data();
}

double* ModelBlocks::Closure(const std::string& viseme, size_t parameter) {
  auto it = closure_.find({viseme, parameter});
  return it == closure_.end() ? nullptr : it->second.data();
}

double* ModelBlocks::Silence(size_t parameter) { return silence_.at(parameter).data(); }
double* ModelBlocks::SilenceAnchor(size_t parameter) { return &anchor_.at(parameter); }

double ModelBlocks::StartAlpha(const std::string& viseme, size_t parameter) const {
  return base_.visemes.at(viseme).parameters.at(base_.parameters.at(parameter)).alpha;
}
double ModelBlocks::StartRightAlpha(size_t parameter) const {
  return base_.silence.at(base_.parameters.at(parameter)).right.alpha;
}
double ModelBlocks::StartLeftAlpha(size_t parameter) const {
  return base_.silence.at(base_.parameters.at(parameter)).left.alpha;
}

model::VisemeModel ModelBlocks::ToModel() const {
  model::VisemeModel m = base_;
  m.exponent_c = exponent_c_;
  const double c = exponent_c_;
  for (size_t p = 0; p < m.parameters.size(); ++p) {
    const std::string& name = m.parameters[p];
    for (const auto& [viseme, blocks] : visemes_) {
      const auto& b = blocks[p];
      m.visemes[viseme].parameters[name] = {b[kAlpha], ThetaFromDecay(b[kDecayBefore], c),
                                            ThetaFromDecay(b[kDecayAfter], c), b[kOffset],
                                            b[kTarget]};
    }
    const auto& s = silence_[p];
    model::Silence& out = m.silence[name];
    out.target = s[kSilenceTarget];
    out.left = {anchor_[p], ThetaFromDecay(s[kLeftDecay], c), s[kLeftOffset]};
    out.right = {s[kRightAlpha], ThetaFromDecay(s[kRightDecay], c), s[kRightOffset]};
  }
  for (model::ClosureRule& rule : m.closure) {
    const auto p = static_cast<size_t>(m.ParameterIndex(rule.parameter));
    const auto& closure = closure_.at({rule.viseme, p});
    rule.ratio = closure[kRatio];
    rule.window_ms = closure[kWindow];
  }
  return m;
}

}  // namespace dvm::fit
