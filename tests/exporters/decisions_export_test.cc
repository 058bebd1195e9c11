// The decisions export (FORMATS.md "motive.decisions/1") carries each
// decision's `uncertain` flag (and the sentence behind it), in JSON and as
// the CSV's last column; decisions written before schema version 3 export as
// not uncertain.
#include "exporters/decisions_export.h"

#include "common/mini_bundle.h"
#include "common/one_box_domain.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <sstream>

namespace motive {
namespace {

using nlohmann::json;

class DecisionsExport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("decisions_export");
    db_ = Database::Open((dir_ / "p.db").string());
    const Domain domain = testing::OneBoxDomain();
    Transaction tx(*db_);
    db_->WriteDomain(domain, "{}", "sha");
    DemoRecord demo;
    demo.info.id = "000001";
    demo.info.fps = 30;
    demo.info.num_frames = 100;
    demo.source_sha256 = "abc";
    demo.pose_source = "gt";
    demo_id_ = db_->WriteDemo(demo);
    db_->ReplaceAutomaticSegments(demo_id_, {{0, 2, 10, 20}, {0, 2, 40, 50}});
    for (const auto& s : db_->ReadSegments(demo_id_)) ids_.push_back(s.id);
    run_.method = "ours";
    run_.program_version = "test";
    run_.status = "complete";
    run_.id = db_->WriteRun(run_);
    SegmentDecision d;
    d.decision = "motion";
    d.margin = 0.02;
    d.observed_cost = 0.3;
    d.uncertain = true;
    d.uncertainty = "3 of 16 resamplings of the measured noise flip it to task.";
    db_->WriteDecision(run_.id, ids_[0], 1, d, ids_);
    d.segment_index = 1;
    d.uncertain = false;
    d.uncertainty = "No resampling of the measured noise flips it.";
    db_->WriteDecision(run_.id, ids_[1], 1, d, ids_);
    db_->WriteGoal(run_.id, demo_id_, {});
    tx.Commit();
  }
  json Export() { return DecisionsJson(*db_, run_, db_->ReadAllDemos()); }

  std::filesystem::path dir_;
  std::unique_ptr<Database> db_;
  int64_t demo_id_ = 0;
  std::vector<int64_t> ids_;
  RunRecord run_;
};

TEST_F(DecisionsExport, JsonCarriesUncertainAndTheSentence) {
  const json out = Export();
  const json& segments = out["demos"][0]["segments"];
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0]["uncertain"], true);
  EXPECT_EQ(segments[0]["uncertainty"], "3 of 16 resamplings of the measured noise flip it to task.");
  EXPECT_EQ(segments[1]["uncertain"], false);
}

TEST_F(DecisionsExport, CsvEndsEachRowWithUncertain) {
  std::istringstream csv(DecisionsCsv(Export()));
  std::string header, first, second;
  std::getline(csv, header);
  std::getline(csv, first);
  std::getline(csv, second);
  EXPECT_EQ(header.substr(header.rfind(',') + 1), "uncertain");
  const auto fields = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  EXPECT_EQ(fields(first), fields(header));
  EXPECT_EQ(first.substr(first.rfind(',') + 1), "true");
  EXPECT_EQ(second.substr(second.rfind(',') + 1), "false");
}

TEST_F(DecisionsExport, ADemoWithoutSegmentsHasAsManyFieldsAsTheHeader) {
  {
    Transaction tx(*db_);
    DemoRecord other;
    other.info.id = "000002";
    other.info.fps = 30;
    other.info.num_frames = 10;
    other.source_sha256 = "def";
    other.pose_source = "gt";
    db_->WriteGoal(run_.id, db_->WriteDemo(other), {"in_storage(cracker_box)"});
    tx.Commit();
  }
  std::istringstream csv(DecisionsCsv(Export()));
  std::string header, line, last;
  std::getline(csv, header);
  while (std::getline(csv, line)) last = line;
  EXPECT_NE(last.find("000002"), std::string::npos) << last;
  EXPECT_EQ(std::count(last.begin(), last.end(), ','), std::count(header.begin(), header.end(), ','));
}

TEST_F(DecisionsExport, DecisionsWrittenBeforeVersionThreeExportAsNotUncertain) {
  ASSERT_EQ(sqlite3_exec(db_->handle(), "UPDATE decisions SET uncertain = NULL, evidence = json_remove(json_remove("
                                        "evidence, '$.uncertain'), '$.uncertainty')",
                         nullptr, nullptr, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(db_->handle());
  const json out = Export();
  for (const auto& s : out["demos"][0]["segments"]) {
    EXPECT_EQ(s["uncertain"], false);
    EXPECT_EQ(s["uncertainty"], "");
  }
}

}  // namespace
}  // namespace motive
