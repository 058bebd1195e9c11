// The rnn baseline (DESIGN.md, "Baselines"): a GRU over per-frame
// object-centric features (every object's world pose and an observed flag),
// hidden states averaged over time, a two-layer MLP and one sigmoid per atom
// of the domain's vocabulary, trained with binary cross-entropy and Adam.
// LibTorch stays inside rnn_baseline.cc: this header does not include it.
#pragma once

#include "reasoning/methods.h"
#include "reasoning/types.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace motive {

struct RnnParams {
  int hidden_size = 32;
  int epochs = 150;
  double learning_rate = 0.01;
  double frames_per_second = 3.0;  ///< the tracks are subsampled to this rate (speed)
};

/// Features per object, in the order of obj_id: position relative to the
/// table centre (3), the first two columns of the rotation (6), observed (1).
inline constexpr int kRnnFeaturesPerObject = 10;

/// The feature sequence of a demo: one row per kept frame (subsampled to
/// `frames_per_second`), kRnnFeaturesPerObject per domain object; an object
/// without a known pose in a frame has zeros and observed = 0.
std::vector<std::vector<float>> RnnFeatures(const Domain& domain, const DemoTracks& tracks,
                                            double frames_per_second);

/// The network and its training. Deterministic: the weights are initialised
/// from a generator seeded by the caller, training is full-batch, and every
/// tensor operation runs on the calling thread (CPU).
class RnnGoalModel {
 public:
  RnnGoalModel(const Domain& domain, RnnParams params = {});
  ~RnnGoalModel();
  RnnGoalModel(const RnnGoalModel&) = delete;
  RnnGoalModel& operator=(const RnnGoalModel&) = delete;

  /// Trains on `demos` against `goals` (one sorted atom set per demo);
  /// returns the final training loss. Throws std::invalid_argument when
  /// there is nothing to train on.
  double Train(const std::vector<const DemoTracks*>& demos, const std::vector<std::vector<std::string>>& goals,
               uint64_t seed);
  /// P(atom ∈ goal) per atom of vocabulary().
  std::vector<double> Probabilities(const DemoTracks& tracks) const;
  /// The atoms with probability above one half, sorted.
  std::vector<std::string> PredictGoal(const DemoTracks& tracks) const;

  const std::vector<std::string>& vocabulary() const;
  bool trained() const;
  /// Hyperparameters and weights as JSON text, and back (throws
  /// std::invalid_argument when shapes or vocabulary differ).
  std::string ToJson() const;
  void FromJson(const std::string& json_text);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The rnn method behind GoalMethod: Train fits a model on the training
/// demos' tracks and true goals (seeded by the run's seed); Run predicts.
std::unique_ptr<GoalMethod> MakeRnnMethod(RnnParams params = {});

}  // namespace motive
