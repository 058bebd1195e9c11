// Replays the fuzzers' seed corpora and every input a fuzzer ever crashed on
// (tests/fuzz/corpus/TARGET, tests/fuzz/regressions/TARGET) through the same
// readers in the ordinary build, so that CI keeps each fixed crash fixed
// without a clang build: each input must parse or be refused with the
// reader's own error (BundleError, MeshError, CommandError), never anything
// else, and where a fuzzer checks more than that (find_query, shell_line) the
// check fails as a std::logic_error.
#include "app/cli.h"
#include "app/find_query.h"
#include "app/pipeline.h"
#include "app/shell.h"
#include "common/mini_bundle.h"
#include "exporters/bundle_reader.h"
#include "render/ply_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;

/// The first byte of a framed input picks 1..64 frames (tests/fuzz/fuzz_input.h).
int FramesOf(const std::string& input) { return input.empty() ? 1 : 1 + static_cast<unsigned char>(input[0]) % 64; }
std::string TextOf(const std::string& input) { return input.empty() ? input : input.substr(1); }

const Domain& MiniDomain() {
  static const Domain domain = ParseDomainJson(testing::MiniDomainJson(), "domain.json");
  return domain;
}

DemoCamera MiniCamera() {
  DemoCamera camera;
  camera.frames.push_back({Eigen::Matrix3d::Identity(), testing::MiniX_CW()});
  return camera;
}

std::vector<std::string> LinesOf(const std::string& input) {
  std::istringstream in(input);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// A decided, labelled segment with one task predicate.
SegmentRow DecidedRow() {
  SegmentRow row;
  row.demo = "000001";
  row.object = "cracker_box";
  row.decision = "task";
  row.margin = 0.26;
  row.task_predicates = {"in_storage(cracker_box)"};
  row.label = "intended";
  return row;
}

/// tests/fuzz/find_query_fuzz.cc: every line a term; KEY!=VALUE matches
/// exactly where KEY=VALUE does not.
void ReadFindQuery(const std::string& input) {
  const SegmentRow decided = DecidedRow();
  const SegmentRow undecided;  // no decision, label or task predicate
  std::vector<FindTerm> terms;
  for (const std::string& line : LinesOf(input)) {
    try {
      terms.push_back(ParseFindTerm(line));
    } catch (const CommandError&) {
    }
  }
  for (const SegmentRow* row : {&decided, &undecided}) {
    (void)MatchesAll(*row, terms);
    for (const FindTerm& term : terms) {
      if (term.op != FindOp::kEq && term.op != FindOp::kNe) continue;
      FindTerm opposite = term;
      opposite.op = term.op == FindOp::kEq ? FindOp::kNe : FindOp::kEq;
      if (Matches(*row, term) == Matches(*row, opposite))
        throw std::logic_error("find: " + term.key + " = and != agree on \"" + term.text + "\"");
    }
  }
}

/// tests/fuzz/shell_line_fuzz.cc: the first byte the shell's context, the
/// rest a line; the code CheckCommandLine gives it (-1 when the shell would
/// not give it to the command table: an unterminated quote, nothing, a verb
/// of the shell).
int CheckShellLine(const std::string& input) {
  if (input.empty()) return -1;
  const auto context = static_cast<unsigned char>(input[0]);
  std::vector<std::string> words;
  try {
    words = SplitCommandLine(input.substr(1));
  } catch (const CommandError&) {
    return -1;
  }
  if (words.empty()) return -1;
  const CommandSpec* spec = FindCommand(words[0]);
  if ((spec && spec->shell_only) || words[0] == "shell") return -1;
  std::ostringstream out, err;
  CommandEnv env;
  env.out = &out;
  env.err = &err;
  env.default_db = "fuzz.db";
  if (context & 1) env.current_demo = "000001";
  if (context & 2) env.current_segment = 2;
  if (context & 4) env.current_frame = 40;
  const int code = CheckCommandLine(words, env);
  if (code < 0 || code > 2) throw std::logic_error("CheckCommandLine gave " + std::to_string(code));
  return code;
}

/// tests/fuzz/set_param_fuzz.cc: every line one --set assignment.
void ApplyAssignments(const std::string& input) { MethodConfig::Defaults("ours").Apply(LinesOf(input)); }

/// The same call each fuzz target makes.
const std::map<std::string, std::function<void(const std::string&)>>& Readers() {
  static const std::map<std::string, std::function<void(const std::string&)>> readers = {
      {"domain_json", [](const std::string& in) { (void)ParseDomainJson(in, "domain.json"); }},
      {"demo_json",
       [](const std::string& in) {
         (void)ParseDemoJson(in, "demo.json", "000001");
         (void)ParseDemoJson(in, "demo.json", "000001", &MiniDomain());
       }},
      {"scene_camera",
       [](const std::string& in) { (void)ParseSceneCamera(TextOf(in), "scene_camera.json", FramesOf(in)); }},
      {"scene_gt",
       [](const std::string& in) {
         const auto poses = ParseSceneGt(TextOf(in), "scene_gt.json", FramesOf(in), MiniDomain());
         (void)ToWorldTracks(poses, nullptr, MiniCamera(), MiniDomain(), 30.0);
       }},
      {"poses_csv",
       [](const std::string& in) {
         FrameScores scores;
         const auto poses = ParsePosesCsv(TextOf(in), "poses.csv", FramesOf(in), MiniDomain(), 1, &scores);
         (void)ToWorldTracks(poses, &scores, MiniCamera(), MiniDomain(), 30.0);
       }},
      {"models_info",
       [](const std::string& in) { (void)ParseModelsInfo(in, "models/models_info.json", MiniDomain()); }},
      {"mesh_ply", [](const std::string& in) { (void)ParsePly(in, "models/obj_000001.ply", 0.001); }},
      {"shell_tokenizer", [](const std::string& in) { (void)SplitCommandLine(in); }},
      {"find_query", ReadFindQuery},
      {"shell_line", [](const std::string& in) { (void)CheckShellLine(in); }},
      {"set_param", ApplyAssignments},
  };
  return readers;
}

TEST(FuzzCorpus, EverySeedAndEveryFormerCrashIsReadOrRefusedCleanly) {
  int inputs = 0;
  for (const char* kind : {"corpus", "regressions"}) {
    const fs::path root = fs::path(MOTIVE_SOURCE_DIR) / "tests" / "fuzz" / kind;
    for (const auto& [target, read] : Readers()) {
      const fs::path folder = root / target;
      if (!fs::is_directory(folder)) continue;
      for (const auto& entry : fs::directory_iterator(folder)) {
        if (!entry.is_regular_file()) continue;
        const std::string input = testing::ReadFile(entry.path());
        ++inputs;
        try {
          read(input);
        } catch (const BundleError& e) {
          const std::string what = e.what();  // one line of bounded length (bundle_reader.h)
          EXPECT_EQ(what.find_first_of("\n\r"), std::string::npos) << entry.path() << ": " << what;
          EXPECT_LE(what.size(), 1024u) << entry.path();
        } catch (const MeshError&) {
        } catch (const CommandError&) {
        } catch (const std::exception& e) {
          ADD_FAILURE() << entry.path() << ": " << typeid(e).name() << ": " << e.what();
        }
      }
    }
  }
  EXPECT_GE(inputs, static_cast<int>(Readers().size()));  // at least one seed per target
}

TEST(FuzzCorpus, SeedsOfTheBundleReadersParse) {
  // The seeds are valid files (from the samples), so that the fuzzers start
  // from inputs that reach deep into the readers.
  const fs::path root = fs::path(MOTIVE_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
  EXPECT_NO_THROW(Readers().at("domain_json")(testing::ReadFile(root / "domain_json" / "kitchen.json")));
  EXPECT_NO_THROW(Readers().at("demo_json")(testing::ReadFile(root / "demo_json" / "demo1.json")));
  EXPECT_NO_THROW(Readers().at("scene_camera")(testing::ReadFile(root / "scene_camera" / "static.bin")));
  EXPECT_NO_THROW(Readers().at("scene_gt")(testing::ReadFile(root / "scene_gt" / "four_frames.bin")));
  EXPECT_NO_THROW(Readers().at("poses_csv")(testing::ReadFile(root / "poses_csv" / "four_frames.bin")));
  EXPECT_NO_THROW(Readers().at("models_info")(testing::ReadFile(root / "models_info" / "symmetric.json")));
  for (const char* seed : {"pyramid_ascii.ply", "pyramid_binary_le.ply", "pyramid_binary_be.ply"})
    EXPECT_NO_THROW(Readers().at("mesh_ply")(testing::ReadFile(root / "mesh_ply" / seed))) << seed;
  // The hostile-mesh issue's file, on which assimp hangs, is refused.
  EXPECT_THROW(Readers().at("mesh_ply")(testing::ReadFile(root / "mesh_ply" / "hanging_header.ply")), MeshError);
}

TEST(FuzzCorpus, SeedsOfTheCommandLineReadersAreAccepted) {
  // Realistic lines, so that the fuzzers start deep in the parsers: every
  // find term and every assignment is accepted, and every shell line would
  // run but the one that leaves out a segment its context does not have (a
  // usage error).
  const fs::path root = fs::path(MOTIVE_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
  for (const auto& entry : fs::directory_iterator(root / "find_query"))
    for (const std::string& line : LinesOf(testing::ReadFile(entry.path())))
      EXPECT_NO_THROW((void)ParseFindTerm(line)) << entry.path() << ": " << line;
  for (const auto& entry : fs::directory_iterator(root / "set_param"))
    EXPECT_NO_THROW(ApplyAssignments(testing::ReadFile(entry.path()))) << entry.path();
  for (const auto& entry : fs::directory_iterator(root / "shell_line")) {
    const bool short_of_a_segment = entry.path().filename() == "split_without_segment.bin";
    EXPECT_EQ(CheckShellLine(testing::ReadFile(entry.path())), short_of_a_segment ? 2 : 0) << entry.path();
  }
}

}  // namespace
}  // namespace motive

namespace motive {
namespace {

// Found by fuzz_poses_csv: an obj_id (or scene_id) too large for an int was
// cast to one (undefined behaviour; UBSan: "outside the range of
// representable values of type 'int'"). Now it is out of range.
TEST(FuzzRegressions, PosesCsvWithAnObjIdBeyondIntIsAnUnknownObject) {
  const std::string csv = "scene_id,im_id,obj_id,score,R,t,time\n1,0," + std::string(50, '1') +
                          ",0.9,1 0 0 0 1 0 0 0 1,0 0 1000,-1\n";
  FrameScores scores;
  try {
    (void)ParsePosesCsv(csv, "poses.csv", 4, MiniDomain(), 1, &scores);
    FAIL() << "accepted";
  } catch (const BundleError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2: obj_id \"1111"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("\" is out of range"), std::string::npos) << e.what();
  }
  const std::string huge_scene = "scene_id,im_id,obj_id,score,R,t,time\n1e300,0,2,0.9,1 0 0 0 1 0 0 0 1,0 0 1000,-1\n";
  EXPECT_THROW((void)ParsePosesCsv(huge_scene, "poses.csv", 4, MiniDomain(), 1, &scores), BundleError);
}

// Found by review after it: a JSON obj_id beyond int was narrowed, so
// 4294967298 became obj_id 2 and was accepted as the cracker box.
TEST(FuzzRegressions, JsonObjIdsBeyondIntAreRefusedNotNarrowed) {
  const std::string gt =
      R"({"0": [{"obj_id": 4294967298, "cam_R_m2c": [1,0,0,0,1,0,0,0,1], "cam_t_m2c": [0,0,1000]}]})";
  EXPECT_THROW((void)ParseSceneGt(gt, "scene_gt.json", 1, MiniDomain()), BundleError);
  std::string domain = testing::MiniDomainJson();
  domain.replace(domain.find("\"obj_id\": 2"), 11, "\"obj_id\": 4294967298");
  EXPECT_THROW((void)ParseDomainJson(domain, "domain.json"), BundleError);
}

}  // namespace
}  // namespace motive
