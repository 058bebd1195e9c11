// The rnn baseline (DESIGN.md, "Baselines"): a GRU over per-frame
// object-centric features (every object's world pose and an observed flag),
// hidden states averaged over time, a two-layer MLP and one sigmoid per atom
// of the domain's vocabulary, trained with binary cross-entropy and Adam.
// LibTorch stays inside rnn_baseline.cc: this header does not include it.
// rnn_baseline.cc is built into one shared library, libmotive_rnn.so, which
// the reasoning tests link and the motive executable dlopens only when the
// rnn method is used (app/rnn_module.h), so that the other commands do not
// pay LibTorch's start-up. Only what MOTIVE_RNN_API marks is exported.
#pragma once

#include "reasoning/methods.h"
#include "reasoning/types.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#define MOTIVE_RNN_API __attribute__((visibility("default")))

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
MOTIVE_RNN_API std::vector<std::vector<float>> RnnFeatures(const Domain& domain, const DemoTracks& tracks,
                                            double frames_per_second);

/// The network and its training. Deterministic: the weights are initialised
/// from a generator seeded by the caller, training is full-batch, and every
/// tensor operation runs on the calling thread (CPU).
class MOTIVE_RNN_API RnnGoalModel {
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
MOTIVE_RNN_API std::unique_ptr<GoalMethod> MakeRnnMethod(RnnParams params = {});

/// What the module and the program that loads it must agree on: the module
/// is handed objects whose layout the loader's build chose (a stale module
/// from other sources would read them wrongly). Bump the first term when a
/// type it reads changes without changing size.
inline constexpr uint64_t kRnnModuleAbi =
    (uint64_t{2} << 56) ^ (uint64_t{sizeof(DemoCase)} << 40) ^ (uint64_t{sizeof(Domain)} << 28) ^
    (uint64_t{sizeof(DemoTracks)} << 16) ^ (uint64_t{sizeof(MethodOutput)} << 8) ^ uint64_t{sizeof(RnnParams)};

/// The name of the module's one C entry point, for dlsym.
inline constexpr char kRnnModuleFactory[] = "motive_rnn_make_method";
using RnnModuleFactory = GoalMethod* (*)(uint64_t abi, const RnnParams* params);

}  // namespace motive

/// The module's entry point: MakeRnnMethod(*params), owned by the caller
/// (delete it through GoalMethod's virtual destructor); null when `abi` is
/// not this build's kRnnModuleAbi. Throws only what allocation throws.
extern "C" MOTIVE_RNN_API motive::GoalMethod* motive_rnn_make_method(uint64_t abi, const motive::RnnParams* params);
