// The only translation unit with LibTorch headers (they are large; compile them once).
#include "reasoning/rnn_baseline.h"

#include "reasoning/atoms.h"

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <type_traits>

namespace motive {

namespace {

using nlohmann::json;

struct NetImpl : torch::nn::Module {
  NetImpl(int input_size, int hidden_size, int outputs)
      : gru(torch::nn::GRUOptions(input_size, hidden_size).batch_first(true)),
        hidden(torch::nn::Linear(hidden_size, hidden_size)),
        output(torch::nn::Linear(hidden_size, outputs)) {
    register_module("gru", gru);
    register_module("hidden", hidden);
    register_module("output", output);
  }

  /// Logits per atom from padded sequences [B, T, F] and their mask [B, T, 1]:
  /// the GRU is causal, so the states of the real frames ignore the padding.
  torch::Tensor forward(const torch::Tensor& sequences, const torch::Tensor& mask) {
    const torch::Tensor states = std::get<0>(gru->forward(sequences));
    const torch::Tensor mean = (states * mask).sum(1) / mask.sum(1).clamp_min(1.0);
    return output->forward(torch::relu(hidden->forward(mean)));
  }

  torch::nn::GRU gru;
  torch::nn::Linear hidden, output;
};
TORCH_MODULE(Net);

// Intra-op threads are a per-thread setting: one each, so that results do
// not depend on how work is split between threads.
void SingleThreaded() {
  if (at::get_num_threads() != 1) at::set_num_threads(1);
}

// A uniform draw in [-1, 1) from 53 random bits: portable, unlike
// std::uniform_real_distribution.
double UniformSymmetric(std::mt19937_64& generator) {
  return 2.0 * static_cast<double>(generator() >> 11) * 0x1.0p-53 - 1.0;
}

struct Batch {
  torch::Tensor sequences, mask;
};

Batch MakeBatch(const std::vector<std::vector<std::vector<float>>>& features, int feature_size) {
  size_t longest = 1;
  for (const auto& f : features) longest = std::max(longest, f.size());
  const int64_t b = static_cast<int64_t>(features.size());
  const int64_t t = static_cast<int64_t>(longest);
  Batch batch;
  batch.sequences = torch::zeros({b, t, feature_size});
  batch.mask = torch::zeros({b, t, 1});
  auto sequences = batch.sequences.accessor<float, 3>();
  auto mask = batch.mask.accessor<float, 3>();
  for (int64_t i = 0; i < b; ++i) {
    const auto& rows = features[static_cast<size_t>(i)];
    for (int64_t k = 0; k < static_cast<int64_t>(rows.size()); ++k) {
      mask[i][k][0] = 1.0f;
      for (int64_t c = 0; c < feature_size; ++c) sequences[i][k][c] = rows[static_cast<size_t>(k)][static_cast<size_t>(c)];
    }
  }
  return batch;
}

}  // namespace

std::vector<std::vector<float>> RnnFeatures(const Domain& domain, const DemoTracks& tracks,
                                            double frames_per_second) {
  std::vector<const ObjectModel*> objects;
  for (const ObjectModel& o : domain.objects) objects.push_back(&o);
  std::sort(objects.begin(), objects.end(), [](const ObjectModel* a, const ObjectModel* b) { return a->obj_id < b->obj_id; });
  const Eigen::Vector2d centre = 0.5 * (domain.table_min + domain.table_max);
  const double fps = tracks.fps > 0 ? tracks.fps : 30.0;
  const int step = std::max(1, static_cast<int>(std::lround(fps / std::max(frames_per_second, 1e-6))));
  std::vector<std::vector<float>> rows;
  for (int frame = 0; frame < tracks.num_frames; frame += step) {
    std::vector<float> row(objects.size() * kRnnFeaturesPerObject, 0.0f);
    for (size_t o = 0; o < objects.size(); ++o) {
      const ObjectTrack* track = tracks.Find(objects[o]->obj_id);
      if (!track || frame >= static_cast<int>(track->samples.size())) continue;
      const PoseSample& sample = track->samples[static_cast<size_t>(frame)];
      if (!sample.known()) continue;
      float* f = &row[o * kRnnFeaturesPerObject];
      const Eigen::Vector3d p = sample.X_WO.translation();
      f[0] = static_cast<float>(p.x() - centre.x());
      f[1] = static_cast<float>(p.y() - centre.y());
      f[2] = static_cast<float>(p.z());
      const Eigen::Matrix3d R = sample.X_WO.rotation();
      for (int k = 0; k < 3; ++k) {
        f[3 + k] = static_cast<float>(R(k, 0));
        f[6 + k] = static_cast<float>(R(k, 1));
      }
      f[9] = 1.0f;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

struct RnnGoalModel::Impl {
  const Domain* domain = nullptr;
  RnnParams params;
  std::vector<std::string> vocabulary;
  int feature_size = 0;
  Net net{nullptr};
  bool trained = false;

  void Build() {
    net = Net(feature_size, params.hidden_size, static_cast<int>(vocabulary.size()));
    net->to(torch::kFloat32);
  }

  void Initialise(uint64_t seed) {
    std::mt19937_64 generator(seed);
    const double bound = 1.0 / std::sqrt(static_cast<double>(params.hidden_size));
    torch::NoGradGuard no_grad;
    for (auto& item : net->named_parameters()) {
      torch::Tensor& p = item.value();
      std::vector<float> values(static_cast<size_t>(p.numel()));
      for (float& v : values) v = static_cast<float>(bound * UniformSymmetric(generator));
      p.copy_(torch::from_blob(values.data(), p.sizes(), torch::kFloat32));
    }
  }
};

RnnGoalModel::RnnGoalModel(const Domain& domain, RnnParams params) : impl_(std::make_unique<Impl>()) {
  if (params.hidden_size < 1 || params.epochs < 0 || !(params.learning_rate > 0))
    throw std::invalid_argument("RnnGoalModel: hidden_size ≥ 1, epochs ≥ 0 and learning_rate > 0 expected");
  impl_->domain = &domain;
  impl_->params = params;
  impl_->vocabulary = AtomVocabulary(domain);
  impl_->feature_size = static_cast<int>(domain.objects.size()) * kRnnFeaturesPerObject;
  if (impl_->vocabulary.empty() || impl_->feature_size == 0)
    throw std::invalid_argument("RnnGoalModel: the domain has no objects or no atoms");
  impl_->Build();
}

RnnGoalModel::~RnnGoalModel() = default;

const std::vector<std::string>& RnnGoalModel::vocabulary() const { return impl_->vocabulary; }
bool RnnGoalModel::trained() const { return impl_->trained; }

double RnnGoalModel::Train(const std::vector<const DemoTracks*>& demos,
                           const std::vector<std::vector<std::string>>& goals, uint64_t seed) {
  if (demos.empty()) throw std::invalid_argument("rnn: no training demos");
  if (demos.size() != goals.size()) throw std::invalid_argument("rnn: one goal per training demo expected");
  SingleThreaded();
  Impl& m = *impl_;
  m.Initialise(seed);
  std::vector<std::vector<std::vector<float>>> features;
  for (const DemoTracks* tracks : demos) features.push_back(RnnFeatures(*m.domain, *tracks, m.params.frames_per_second));
  const Batch batch = MakeBatch(features, m.feature_size);
  torch::Tensor targets = torch::zeros({static_cast<int64_t>(demos.size()), static_cast<int64_t>(m.vocabulary.size())});
  {
    auto t = targets.accessor<float, 2>();
    for (size_t i = 0; i < goals.size(); ++i)
      for (size_t a = 0; a < m.vocabulary.size(); ++a)
        t[static_cast<int64_t>(i)][static_cast<int64_t>(a)] = SetContains(goals[i], m.vocabulary[a]) ? 1.0f : 0.0f;
  }
  m.net->train();
  torch::optim::Adam optimizer(m.net->parameters(), torch::optim::AdamOptions(m.params.learning_rate));
  double loss_value = 0.0;
  for (int epoch = 0; epoch < m.params.epochs; ++epoch) {
    optimizer.zero_grad();
    const torch::Tensor loss =
        torch::binary_cross_entropy_with_logits(m.net->forward(batch.sequences, batch.mask), targets);
    loss.backward();
    optimizer.step();
    loss_value = loss.item<double>();
  }
  m.trained = true;
  return loss_value;
}

std::vector<double> RnnGoalModel::Probabilities(const DemoTracks& tracks) const {
  SingleThreaded();
  Impl& m = *impl_;
  torch::NoGradGuard no_grad;
  m.net->eval();
  const Batch batch = MakeBatch({RnnFeatures(*m.domain, tracks, m.params.frames_per_second)}, m.feature_size);
  const torch::Tensor p = torch::sigmoid(m.net->forward(batch.sequences, batch.mask)).contiguous();
  std::vector<double> out;
  auto a = p.accessor<float, 2>();
  for (int64_t k = 0; k < p.size(1); ++k) out.push_back(a[0][k]);
  return out;
}

std::vector<std::string> RnnGoalModel::PredictGoal(const DemoTracks& tracks) const {
  const std::vector<double> p = Probabilities(tracks);
  std::vector<std::string> goal;
  for (size_t a = 0; a < p.size(); ++a)
    if (p[a] > 0.5) goal.push_back(impl_->vocabulary[a]);
  return SortedUnique(std::move(goal));
}

std::string RnnGoalModel::ToJson() const {
  const Impl& m = *impl_;
  json weights = json::object();
  for (const auto& item : m.net->named_parameters()) {
    const torch::Tensor p = item.value().detach().contiguous();
    std::vector<float> values(p.data_ptr<float>(), p.data_ptr<float>() + p.numel());
    weights[item.key()] = {{"shape", p.sizes().vec()}, {"values", values}};
  }
  return json{{"hidden_size", m.params.hidden_size},
              {"epochs", m.params.epochs},
              {"learning_rate", m.params.learning_rate},
              {"frames_per_second", m.params.frames_per_second},
              {"vocabulary", m.vocabulary},
              {"trained", m.trained},
              {"weights", weights}}
      .dump();
}

void RnnGoalModel::FromJson(const std::string& text) {
  Impl& m = *impl_;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.contains("weights") || !j.contains("vocabulary"))
    throw std::invalid_argument("rnn: stored parameters have no weights");
  if (j["vocabulary"].get<std::vector<std::string>>() != m.vocabulary)
    throw std::invalid_argument("rnn: the stored model was trained on another vocabulary");
  m.params.hidden_size = j.at("hidden_size").get<int>();
  m.params.epochs = j.at("epochs").get<int>();
  m.params.learning_rate = j.at("learning_rate").get<double>();
  m.params.frames_per_second = j.at("frames_per_second").get<double>();
  m.Build();
  torch::NoGradGuard no_grad;
  for (auto& item : m.net->named_parameters()) {
    if (!j["weights"].contains(item.key())) throw std::invalid_argument("rnn: stored weights lack " + item.key());
    const json& w = j["weights"][item.key()];
    std::vector<float> values = w.at("values").get<std::vector<float>>();
    if (w.at("shape").get<std::vector<int64_t>>() != item.value().sizes().vec() ||
        static_cast<int64_t>(values.size()) != item.value().numel())
      throw std::invalid_argument("rnn: stored weights " + item.key() + " have another shape");
    item.value().copy_(torch::from_blob(values.data(), item.value().sizes(), torch::kFloat32));
  }
  m.trained = j.value("trained", true);
}

namespace {

class RnnMethod : public GoalMethod {
 public:
  explicit RnnMethod(RnnParams params) : params_(params) {}
  std::string name() const override { return "rnn"; }
  bool Trains() const override { return true; }
  bool RunsUntrained() const override { return false; }
  bool RunsConcurrently() const override { return false; }

  void Train(const std::vector<const DemoCase*>& training, uint64_t seed) override {
    std::vector<const DemoTracks*> tracks;
    std::vector<std::vector<std::string>> goals;
    for (const DemoCase* demo : training) {
      if (!demo->info.has_goal) continue;
      tracks.push_back(&demo->tracks);
      goals.push_back(demo->info.goal);
    }
    if (tracks.empty()) throw std::invalid_argument("rnn: no training demo has a ground-truth goal");
    Model(*training.front()->domain);
    training_demos_ = static_cast<int>(tracks.size());
    final_loss_ = model_->Train(tracks, goals, seed);
  }

  std::string ParametersJson() const override {
    if (!model_) return json{{"trained", false}}.dump();
    json j = json::parse(model_->ToJson());
    j["training_demos"] = training_demos_;
    j["final_training_loss"] = final_loss_;
    return j.dump();
  }

  void LoadParametersJson(const std::string& text) override { pending_json_ = text; }

  MethodOutput Run(const DemoCase& demo) const override {
    if (!model_) {
      if (pending_json_.empty()) throw std::logic_error("rnn: not trained and no stored model");
      Model(*demo.domain).FromJson(pending_json_);
    }
    return {model_->PredictGoal(demo.tracks), {}};
  }

 private:
  RnnGoalModel& Model(const Domain& domain) const {
    if (!model_) model_ = std::make_unique<RnnGoalModel>(domain, params_);
    return *model_;
  }

  RnnParams params_;
  mutable std::unique_ptr<RnnGoalModel> model_;
  std::string pending_json_;
  int training_demos_ = 0;
  double final_loss_ = 0.0;
};

}  // namespace

std::unique_ptr<GoalMethod> MakeRnnMethod(RnnParams params) { return std::make_unique<RnnMethod>(params); }

}  // namespace motive

extern "C" motive::GoalMethod* motive_rnn_make_method(uint64_t abi, const motive::RnnParams* params) {
  static_assert(std::is_same_v<decltype(&motive_rnn_make_method), motive::RnnModuleFactory>);
  if (abi != motive::kRnnModuleAbi) return nullptr;
  return motive::MakeRnnMethod(params ? *params : motive::RnnParams{}).release();
}
