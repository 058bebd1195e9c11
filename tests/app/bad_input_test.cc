// Bad input, class by class (docs/reliability.md, "Bad input: every class
// and its message"): each refusal exits 1 with one line on standard error
// that names the file and the frame, line or key and says what is wrong, and
// leaves the project file byte for byte as it was; a usage error exits 2.
// import_test.cc's BadInputTest holds the first bundle cases and the other
// suites (edit, find, overlay, schema fixtures, security) theirs; these are
// the classes nothing else checked.
#include "app/cli.h"
#include "app/shell.h"
#include "common/files.h"
#include "common/mini_bundle.h"
#include "common/mini_import_fixture.h"
#include "common/run_motive.h"
#include "common/suite_project.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <algorithm>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::EditJson;
using testing::ReadFile;
using testing::RunInProcess;
using testing::WriteFile;

using testing::CountLines;

/// Sets field `field` (0-based) of line `line` (1-based) of a CSV file.
void SetCsvField(const fs::path& path, int line, size_t field, const std::string& value) {
  std::istringstream in(ReadFile(path));
  std::ostringstream out;
  std::string text;
  for (int n = 1; std::getline(in, text); ++n) {
    if (n == line) {
      std::vector<std::string> fields;
      std::string f;
      std::istringstream split(text);
      while (std::getline(split, f, ',')) fields.push_back(f);
      fields.at(field) = value;
      text.clear();
      for (size_t i = 0; i < fields.size(); ++i) text += (i ? "," : "") + fields[i];
    }
    out << text << "\n";
  }
  WriteFile(path, out.str());
}

// ------------------------------------------------------------ the bundle

struct BundleCase {
  std::string name;
  std::function<void(const fs::path& bundle)> damage;
  std::vector<std::string> expected;  ///< parts of the one error line
  std::vector<std::string> extra_args = {};
  bool fresh_fails = true;  ///< also refused into a project file that does not exist yet
};

const char* const kDemo = "demos/000002/demo.json";
const char* const kCamera = "demos/000002/scene_camera.json";
const char* const kGt = "demos/000002/scene_gt.json";
const char* const kCsv = "demos/000002/poses.csv";
const std::vector<std::string> kCsvPoses = {"--poses", "csv"};

std::function<void(const fs::path&)> Edit(const std::string& file, std::function<void(json&)> edit) {
  return [file, edit](const fs::path& b) { EditJson(b / file, edit); };
}
std::function<void(const fs::path&)> Write(const std::string& file, const std::string& text) {
  return [file, text](const fs::path& b) { WriteFile(b / file, text); };
}
std::function<void(const fs::path&)> Remove(const std::string& file) {
  return [file](const fs::path& b) { fs::remove_all(b / file); };
}
std::function<void(const fs::path&)> CsvField(int line, size_t field, const std::string& value) {
  return [=](const fs::path& b) { SetCsvField(b / kCsv, line, field, value); };
}

std::vector<BundleCase> DatasetCases() {
  return {
      {"not_a_folder", Remove(""), {"bundle: not a dataset folder"}},
      {"demos_missing", Remove("demos"), {"demos/: missing: a dataset has one folder per demonstration under demos/"}},
      {"demo_folder_empty",
       [](const fs::path& b) {
         fs::remove_all(b / "demos/000002");
         fs::create_directories(b / "demos/000002");
       },
       {"demos/000002/demo.json: missing"}},
      {"domain_differs_from_the_project", Edit("domain.json", [](json& j) { j["cook_seconds"] = 0.3; }),
       {"domain.json: the domain or its models differ from the ones in ", " (use --replace to import them anyway)"},
       {},
       /*fresh_fails=*/false},
  };
}

std::vector<BundleCase> DomainCases() {
  const std::string f = "domain.json";
  return {
      {"missing", Remove(f), {"domain.json: missing"}},
      {"top_level_array", Write(f, "[]"), {"domain.json: expected a JSON object at the top level, found array"}},
      {"name_not_text", Edit(f, [](json& j) { j["name"] = 5; }), {"domain.json: name must be a string, found number"}},
      {"no_table", Edit(f, [](json& j) { j.erase("table"); }), {"domain.json: missing required field \"table\""}},
      {"table_not_an_object", Edit(f, [](json& j) { j["table"] = {0, 1}; }),
       {"domain.json: table: expected an object, found array"}},
      {"table_min_three_numbers", Edit(f, [](json& j) { j["table"]["min"] = {0, 0, 0}; }),
       {"domain.json: table: min has 3 numbers, expected 2"}},
      {"table_max_not_a_number", Edit(f, [](json& j) { j["table"]["max"][1] = "wide"; }),
       {"domain.json: table: max[1] must be a number, found string"}},
      {"table_inverted", Edit(f, [](json& j) { j["table"]["max"] = {-1, -1}; }),
       {"domain.json: table: max must exceed min in x and y"}},
      {"no_regions", Edit(f, [](json& j) { j.erase("regions"); }), {"domain.json: missing required field \"regions\""}},
      {"regions_not_an_object", Edit(f, [](json& j) { j["regions"] = json::array(); }),
       {"domain.json: regions must be an object of name → polygon, found array"}},
      {"region_not_an_array", Edit(f, [](json& j) { j["regions"]["storage"] = 5; }),
       {"domain.json: regions.storage must be an array of [x, y] points"}},
      {"region_vertex_three_numbers", Edit(f, [](json& j) { j["regions"]["storage"][0] = {0.3, 0.55, 0.0}; }),
       {"domain.json: regions.storage: vertex 0 has 3 numbers, expected 2"}},
      {"region_two_vertices", Edit(f, [](json& j) { j["regions"]["storage"] = {{0, 0}, {1, 1}}; }),
       {"domain.json: regions.storage: a polygon needs at least 3 vertices, found 2"}},
      {"region_repeats_a_vertex",
       Edit(f, [](json& j) { j["regions"]["storage"] = {{0.3, 0.55}, {0.3, 0.55}, {0.9, 0.8}}; }),
       {"domain.json: regions.storage: polygon repeats vertex 0"}},
      {"region_zero_area", Edit(f, [](json& j) { j["regions"]["storage"] = {{0.0, 0.0}, {0.5, 0.0}, {1.0, 0.0}}; }),
       {"domain.json: regions.storage: polygon has zero area"}},
      {"region_predicates_not_an_object", Edit(f, [](json& j) { j["region_predicates"] = json::array(); }),
       {"domain.json: region_predicates must be an object of name → [region, ...]"}},
      {"region_predicate_not_an_array", Edit(f, [](json& j) { j["region_predicates"]["in_storage"] = "storage"; }),
       {"domain.json: region_predicates.in_storage must be an array of region names, found string"}},
      {"region_predicate_entry_not_text", Edit(f, [](json& j) { j["region_predicates"]["in_storage"] = {1}; }),
       {"domain.json: region_predicates.in_storage entry must be a string, found number"}},
      {"region_predicate_unknown_region", Edit(f, [](json& j) { j["region_predicates"]["in_storage"] = {"attic"}; }),
       {"domain.json: region_predicates.in_storage: unknown region \"attic\""}},
      {"no_objects", Edit(f, [](json& j) { j.erase("objects"); }), {"domain.json: missing required field \"objects\""}},
      {"objects_empty", Edit(f, [](json& j) { j["objects"] = json::object(); }),
       {"domain.json: objects must be a non-empty object of name → {obj_id}"}},
      {"object_name_with_a_space",
       Edit(f,
            [](json& j) {
              j["objects"]["cracker box"] = j["objects"]["cracker_box"];
              j["objects"].erase("cracker_box");
            }),
       {"domain.json: objects: \"cracker box\" is not an object name: letters, digits, '_', '-' and '.' only"}},
      {"object_not_an_object", Edit(f, [](json& j) { j["objects"]["bowl"] = 13; }),
       {"domain.json: objects.bowl: expected an object, found number"}},
      {"object_without_obj_id", Edit(f, [](json& j) { j["objects"]["bowl"].erase("obj_id"); }),
       {"domain.json: objects.bowl: missing required field \"obj_id\""}},
      {"obj_id_not_an_integer", Edit(f, [](json& j) { j["objects"]["bowl"]["obj_id"] = "13"; }),
       {"domain.json: objects.bowl.obj_id must be an integer, found string"}},
      {"obj_id_zero", Edit(f, [](json& j) { j["objects"]["bowl"]["obj_id"] = 0; }),
       {"domain.json: objects.bowl.obj_id must be positive"}},
      {"obj_id_beyond_int", Edit(f, [](json& j) { j["objects"]["bowl"]["obj_id"] = 4294967309LL; }),
       {"domain.json: objects.bowl.obj_id is too large"}},
      // Objects are read in name order: bowl, cracker_box, tomato_soup_can.
      {"obj_id_used_twice", Edit(f, [](json& j) { j["objects"]["tomato_soup_can"]["obj_id"] = 2; }),
       {"domain.json: objects.tomato_soup_can: obj_id 2 is used twice"}},
      {"flag_not_a_boolean", Edit(f, [](json& j) { j["objects"]["bowl"]["container"] = "yes"; }),
       {"domain.json: objects.bowl.container must be true or false, found string"}},
      {"mesh_not_text", Edit(f, [](json& j) { j["objects"]["bowl"]["mesh"] = 5; }),
       {"domain.json: objects.bowl.mesh must be a string, found number"}},
      {"cook_seconds_not_a_number", Edit(f, [](json& j) { j["cook_seconds"] = "2"; }),
       {"domain.json: cook_seconds must be a number, found string"}},
      {"cook_seconds_negative", Edit(f, [](json& j) { j["cook_seconds"] = -1; }),
       {"domain.json: cook_seconds must not be negative"}},
      {"linked_outside_the_dataset",
       [](const fs::path& b) {
         WriteFile(b.parent_path() / "elsewhere.json", testing::MiniDomainJson());
         fs::remove(b / "domain.json");
         fs::create_symlink(b.parent_path() / "elsewhere.json", b / "domain.json");
       },
       {"domain.json: is a link to ", "elsewhere.json, outside the dataset folder"}},
  };
}

std::vector<BundleCase> ModelCases() {
  const std::string info = "models/models_info.json";
  return {
      {"no_mesh_for_an_object", Remove("models/obj_000004.ply"),
       {"models/: no mesh for tomato_soup_can (obj_id 4): expected models/obj_000004.ply, .obj or .stl"}},
      {"named_mesh_missing", Edit("domain.json", [](json& j) { j["objects"]["bowl"]["mesh"] = "models/nope.ply"; }),
       {"models/nope.ply: missing (mesh of bowl)"}},
      {"models_info_does_not_parse", Write(info, "{\"2\": "),
       {"models/models_info.json: JSON does not parse: parse error at line 1, column 7"}},
      {"diameter_not_a_number", Edit(info, [](json& j) { j["2"]["diameter"] = "big"; }),
       {"models/models_info.json: obj_id 2: diameter must be a number, found string"}},
  };
}

std::vector<BundleCase> DemoJsonCases() {
  return {
      {"top_level_array", Write(kDemo, "[1, 2]"),
       {"demos/000002/demo.json: expected a JSON object at the top level, found array"}},
      {"no_fps", Edit(kDemo, [](json& j) { j.erase("fps"); }),
       {"demos/000002/demo.json: missing required field \"fps\""}},
      {"fps_null", Edit(kDemo, [](json& j) { j["fps"] = nullptr; }),
       {"demos/000002/demo.json: fps must be a number, found null"}},
      {"fps_zero", Edit(kDemo, [](json& j) { j["fps"] = 0; }), {"demos/000002/demo.json: fps must be positive"}},
      {"fps_negative", Edit(kDemo, [](json& j) { j["fps"] = -30; }), {"demos/000002/demo.json: fps must be positive"}},
      {"num_frames_fractional", Edit(kDemo, [](json& j) { j["num_frames"] = 30.5; }),
       {"demos/000002/demo.json: num_frames must be an integer, found number"}},
      {"num_frames_zero", Edit(kDemo, [](json& j) { j["num_frames"] = 0; }),
       {"demos/000002/demo.json: num_frames must be in 1..1000000"}},
      {"num_frames_too_many", Edit(kDemo, [](json& j) { j["num_frames"] = 1000001; }),
       {"demos/000002/demo.json: num_frames must be in 1..1000000"}},
      {"task_not_text", Edit(kDemo, [](json& j) { j["task"] = 5; }),
       {"demos/000002/demo.json: task must be a string, found number"}},
      {"goal_not_an_array", Edit(kDemo, [](json& j) { j["goal"] = "in_storage(cracker_box)"; }),
       {"demos/000002/demo.json: goal must be an array of atoms, found string"}},
      {"goal_atom_not_text", Edit(kDemo, [](json& j) { j["goal"] = {1}; }),
       {"demos/000002/demo.json: goal[0] must be a string, found number"}},
      {"blocking_object_not_text", Edit(kDemo, [](json& j) { j["blocking_object"] = 3; }),
       {"demos/000002/demo.json: blocking_object must be a string, found number"}},
      {"video_not_text", Edit(kDemo, [](json& j) { j["video"] = 3; }),
       {"demos/000002/demo.json: video must be a string, found number"}},
      {"video_named_but_missing", Edit(kDemo, [](json& j) { j["video"] = "rgb.mp4"; }),
       {"demos/000002/rgb.mp4: video is missing"}},
  };
}

std::vector<BundleCase> SceneCameraCases() {
  auto frame0 = [](std::function<void(json&)> edit) { return Edit(kCamera, [edit](json& j) { edit(j["0"]); }); };
  return {
      {"missing", Remove(kCamera), {"demos/000002/scene_camera.json: missing"}},
      {"empty_object", Write(kCamera, "{}"),
       {"demos/000002/scene_camera.json: expected an object of frame → camera"}},
      {"frame_key_not_a_number", Edit(kCamera, [](json& j) { j["x"] = j["0"]; }),
       {"demos/000002/scene_camera.json: frame key \"x\" is not a frame index"}},
      {"frame_key_negative", Edit(kCamera, [](json& j) { j["-1"] = j["0"]; }),
       {"demos/000002/scene_camera.json: frame key \"-1\" is not a frame index (decimal digits without sign, spaces "
        "or leading zeros)"}},
      {"frame_not_an_object", Write(kCamera, "{\"0\": 5}"),
       {"demos/000002/scene_camera.json: frame \"0\": expected an object, found number"}},
      {"no_cam_K", frame0([](json& c) { c.erase("cam_K"); }),
       {"demos/000002/scene_camera.json: frame \"0\": missing required field \"cam_K\""}},
      {"no_cam_t_w2c", frame0([](json& c) { c.erase("cam_t_w2c"); }),
       {"demos/000002/scene_camera.json: frame \"0\": missing required field \"cam_t_w2c\""}},
      {"cam_K_eight_numbers", frame0([](json& c) { c["cam_K"].erase(8); }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_K has 8 numbers, expected 9"}},
      {"cam_K_not_an_array", frame0([](json& c) { c["cam_K"] = json::object(); }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_K must be an array of 9 numbers, found object"}},
      {"cam_K_entry_not_a_number", frame0([](json& c) { c["cam_K"][0] = "600"; }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_K[0] must be a number, found string"}},
      {"cam_K_not_finite",
       [](const fs::path& b) {
         std::string text = ReadFile(b / kCamera);
         text.replace(text.find("600.0"), 5, "1e400");
         WriteFile(b / kCamera, text);
       },
       {"demos/000002/scene_camera.json: JSON does not parse: number 1e400 is not finite, at line"}},
      {"cam_K_focal_length_zero", frame0([](json& c) { c["cam_K"][4] = 0; }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_K must have positive focal lengths"}},
      {"cam_K_last_row", frame0([](json& c) { c["cam_K"][8] = 2; }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_K's last row must be 0 0 1"}},
      {"cam_R_w2c_not_a_rotation", frame0([](json& c) { c["cam_R_w2c"] = {2, 0, 0, 0, -2, 0, 0, 0, -2}; }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_R_w2c is not a rotation: entry 0 is 2, beyond ±1"}},
      {"cam_R_w2c_reflection", frame0([](json& c) { c["cam_R_w2c"] = {-1, 0, 0, 0, 1, 0, 0, 0, 1}; }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_R_w2c is a reflection (determinant < 0), not a rotation"}},
      {"cam_t_w2c_two_numbers", frame0([](json& c) { c["cam_t_w2c"] = {1, 2}; }),
       {"demos/000002/scene_camera.json: frame \"0\": cam_t_w2c has 2 numbers, expected 3"}},
      {"some_frames_only",
       Edit(kCamera,
            [](json& j) {
              for (int f = 1; f < 10; ++f) j[std::to_string(f)] = j["0"];
            }),
       {"demos/000002/scene_camera.json: frame \"10\" is missing (list frame \"0\" only for a static camera, or every "
        "frame)"}},
  };
}

std::vector<BundleCase> SceneGtCases() {
  auto entry = [](std::function<void(json&)> edit) { return Edit(kGt, [edit](json& j) { edit(j["5"][0]); }); };
  return {
      {"missing_and_no_poses_csv",
       [](const fs::path& b) {
         fs::remove(b / kGt);
         fs::remove(b / kCsv);
       },
       {"demos/000002/scene_gt.json: missing"}},
      {"not_an_object", Write(kGt, "[]"), {"demos/000002/scene_gt.json: expected an object of frame → [poses]"}},
      {"frame_key_not_a_number", Edit(kGt, [](json& j) { j["five"] = j["5"]; }),
       {"demos/000002/scene_gt.json: frame key \"five\" is not a frame index"}},
      {"frame_key_negative", Edit(kGt, [](json& j) { j["-1"] = j["5"]; }),
       {"demos/000002/scene_gt.json: frame key \"-1\" is not a frame index (decimal digits without sign, spaces or "
        "leading zeros)"}},
      {"frame_not_an_array", Edit(kGt, [](json& j) { j["5"] = json::object(); }),
       {"demos/000002/scene_gt.json: frame \"5\" must be an array of poses, found object"}},
      {"entry_not_an_object", Edit(kGt, [](json& j) { j["5"][0] = 7; }),
       {"demos/000002/scene_gt.json: frame \"5\", entry 0: expected an object, found number"}},
      {"no_obj_id", entry([](json& e) { e.erase("obj_id"); }),
       {"demos/000002/scene_gt.json: frame \"5\", entry 0: missing required field \"obj_id\""}},
      {"obj_id_not_an_integer", entry([](json& e) { e["obj_id"] = "2"; }),
       {"demos/000002/scene_gt.json: frame \"5\", entry 0: obj_id must be an integer, found string"}},
      {"obj_id_negative", entry([](json& e) { e["obj_id"] = -2; }),
       {"demos/000002/scene_gt.json: frame \"5\", entry 0: unknown obj_id -2 (not in domain.json)"}},
      {"obj_id_beyond_int", entry([](json& e) { e["obj_id"] = 4294967298LL; }),
       {"demos/000002/scene_gt.json: frame \"5\", entry 0: unknown obj_id 4294967298 (not in domain.json)"}},
      {"no_cam_t_m2c", entry([](json& e) { e.erase("cam_t_m2c"); }),
       {"demos/000002/scene_gt.json: frame \"5\", obj_id 2: missing required field \"cam_t_m2c\""}},
      {"cam_R_m2c_entry_not_a_number", entry([](json& e) { e["cam_R_m2c"][0] = "one"; }),
       {"demos/000002/scene_gt.json: frame \"5\", obj_id 2: cam_R_m2c[0] must be a number, found string"}},
      {"cam_R_m2c_reflection", entry([](json& e) { e["cam_R_m2c"] = {-1, 0, 0, 0, 1, 0, 0, 0, 1}; }),
       {"demos/000002/scene_gt.json: frame \"5\", obj_id 2: cam_R_m2c is a reflection (determinant < 0), not a "
        "rotation"}},
      {"cam_t_m2c_four_numbers", entry([](json& e) { e["cam_t_m2c"].push_back(1); }),
       {"demos/000002/scene_gt.json: frame \"5\", obj_id 2: cam_t_m2c has 4 numbers, expected 3"}},
      {"object_listed_twice", Edit(kGt, [](json& j) { j["5"].push_back(j["5"][0]); }),
       {"demos/000002/scene_gt.json: frame \"5\", obj_id 2: listed twice in the frame"}},
  };
}

std::vector<BundleCase> PosesCsvCases() {
  // Line 2 is frame 0 of the cracker box (obj_id 2); demo 000002 is scene 2.
  return {
      {"missing", Remove(kCsv), {"demos/000002/poses.csv: missing"}, kCsvPoses},
      {"demo_folder_not_a_number",
       [](const fs::path& b) { fs::rename(b / "demos/000002", b / "demos/abc"); },
       {"demos/abc/poses.csv: the demo folder name \"abc\" is not a number, so no scene_id can match it"},
       kCsvPoses},
      {"empty", Write(kCsv, ""),
       {"demos/000002/poses.csv: empty file: expected the header scene_id,im_id,obj_id,score,R,t,time"},
       kCsvPoses},
      {"wrong_header", CsvField(1, 0, "scene"),
       {"demos/000002/poses.csv: line 1: expected the header scene_id,im_id,obj_id,score,R,t,time"},
       kCsvPoses},
      {"scene_id_not_an_integer", CsvField(2, 0, "two"), {"demos/000002/poses.csv: line 2: scene_id \"two\" is not a decimal integer"},
       kCsvPoses},
      {"im_id_not_an_integer", CsvField(2, 1, "1.5"), {"demos/000002/poses.csv: line 2: im_id \"1.5\" is not a decimal integer"},
       kCsvPoses},
      {"obj_id_not_an_integer", CsvField(2, 2, "box"), {"demos/000002/poses.csv: line 2: obj_id \"box\" is not a decimal integer"},
       kCsvPoses},
      {"scene_id_of_another_demo", CsvField(2, 0, "9"),
       {"demos/000002/poses.csv: line 2: scene_id 9 does not match the demo (2)"},
       kCsvPoses},
      {"im_id_out_of_range", CsvField(2, 1, "30"), {"demos/000002/poses.csv: line 2: im_id 30 is outside 0..29"},
       kCsvPoses},
      {"unknown_obj_id", CsvField(2, 2, "77"),
       {"demos/000002/poses.csv: line 2: unknown obj_id 77 (not in domain.json)"},
       kCsvPoses},
      {"R_eight_numbers", CsvField(2, 4, "1 0 0 0 1 0 0 0"),
       {"demos/000002/poses.csv: line 2: R has 8 numbers, expected 9"},
       kCsvPoses},
      {"R_not_a_number", CsvField(2, 4, "1 0 0 0 x 0 0 0 1"),
       {"demos/000002/poses.csv: line 2: R: \"x\" is not a decimal number"},
       kCsvPoses},
      {"R_not_finite", CsvField(2, 4, "nan 0 0 0 1 0 0 0 1"), {"demos/000002/poses.csv: line 2: R is not finite"},
       kCsvPoses},
      {"R_not_a_rotation", CsvField(2, 4, "5 0 0 0 1 0 0 0 1"),
       {"demos/000002/poses.csv: line 2: R is not a rotation: entry 0 is 5, beyond ±1"},
       kCsvPoses},
      {"R_reflection", CsvField(2, 4, "-1 0 0 0 1 0 0 0 1"),
       {"demos/000002/poses.csv: line 2: R is a reflection (determinant < 0), not a rotation"},
       kCsvPoses},
      {"t_two_numbers", CsvField(2, 5, "1 2"), {"demos/000002/poses.csv: line 2: t has 2 numbers, expected 3"},
       kCsvPoses},
  };
}

std::vector<BundleCase> CameraJsonCases() {
  return {
      {"does_not_parse", Write("camera.json", "{"),
       {"camera.json: JSON does not parse: parse error at line 1, column 2"}},
      {"not_an_object", Write("camera.json", "[]"), {"camera.json: expected an object, found array"}},
      {"no_height", Write("camera.json", "{\"width\": 640}"), {"camera.json: missing required field \"height\""}},
      {"width_not_a_number", Write("camera.json", "{\"width\": \"640\", \"height\": 480}"),
       {"camera.json: width must be a number, found string"}},
  };
}

class BundleBadInput : public testing::MiniImportTest, public ::testing::WithParamInterface<BundleCase> {
 protected:
  BundleBadInput() : MiniImportTest("bad_input") {}
};

TEST_P(BundleBadInput, FailsWithOneLineNamingTheFileAndLeavesTheProjectAsItWas) {
  // A project that holds a good import of demo 000001; the bundle adds 000002.
  const fs::path good = dir_ / "good";
  testing::WriteMiniBundle(good, 1);
  ASSERT_EQ(RunInProcess({"import", good.string(), "--db", db_}).code, 0);
  ASSERT_FALSE(fs::exists(db_ + "-wal"));
  const std::string before = ReadFile(db_);

  GetParam().damage(bundle_);
  std::vector<std::string> args = {"import", bundle_.string(), "--db", db_};
  args.insert(args.end(), GetParam().extra_args.begin(), GetParam().extra_args.end());
  const CommandResult r = RunInProcess(args);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_EQ(CountLines(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("error: " + bundle_.string(), 0), 0u) << "the line names the bundle's file: " << r.err;
  for (const auto& part : GetParam().expected)
    EXPECT_NE(r.err.find(part), std::string::npos) << "want \"" << part << "\" in: " << r.err;
  EXPECT_TRUE(ReadFile(db_) == before) << "the project file changed";

  if (!GetParam().fresh_fails) return;
  // Into a project file that does not exist yet: none is created.
  const std::string fresh = (dir_ / "fresh.db").string();
  args[3] = fresh;
  EXPECT_EQ(RunInProcess(args).code, 1);
  EXPECT_FALSE(fs::exists(fresh));
}

const auto kCaseName = [](const auto& info) { return info.param.name; };
INSTANTIATE_TEST_SUITE_P(Dataset, BundleBadInput, ::testing::ValuesIn(DatasetCases()), kCaseName);
INSTANTIATE_TEST_SUITE_P(DomainJson, BundleBadInput, ::testing::ValuesIn(DomainCases()), kCaseName);
INSTANTIATE_TEST_SUITE_P(Models, BundleBadInput, ::testing::ValuesIn(ModelCases()), kCaseName);
INSTANTIATE_TEST_SUITE_P(DemoJson, BundleBadInput, ::testing::ValuesIn(DemoJsonCases()), kCaseName);
INSTANTIATE_TEST_SUITE_P(SceneCamera, BundleBadInput, ::testing::ValuesIn(SceneCameraCases()), kCaseName);
INSTANTIATE_TEST_SUITE_P(SceneGt, BundleBadInput, ::testing::ValuesIn(SceneGtCases()), kCaseName);
INSTANTIATE_TEST_SUITE_P(PosesCsv, BundleBadInput, ::testing::ValuesIn(PosesCsvCases()), kCaseName);
INSTANTIATE_TEST_SUITE_P(CameraJson, BundleBadInput, ::testing::ValuesIn(CameraJsonCases()), kCaseName);

// ------------------------------------------------------- the project file

class ProjectFileBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir("bad_project");
    testing::WriteMiniBundle(dir_ / "mini", 1, 10);
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// `args --db path`: exit 1, one line naming the file and `words`, the file as it was.
  void ExpectRefused(std::vector<std::string> args, const std::string& path, const std::string& words) {
    const bool existed = fs::exists(path);
    const std::string before = existed && !fs::is_directory(path) ? ReadFile(path) : "";
    args.insert(args.end(), {"--db", path});
    const CommandResult r = RunInProcess(args);
    EXPECT_EQ(r.code, 1) << args[0] << ": " << r.out << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("error: " + path + ": " + words), std::string::npos) << args[0] << ": " << r.err;
    EXPECT_EQ(fs::exists(path), existed);
    if (existed && !fs::is_directory(path)) {
      EXPECT_TRUE(ReadFile(path) == before) << args[0] << " changed " << path;
    }
    EXPECT_FALSE(fs::exists(path + "-wal")) << args[0];
  }
  fs::path dir_;
};

TEST_F(ProjectFileBadInput, AMissingFileIsNamedAndNotCreatedByReaders) {
  const std::string path = (dir_ / "none.db").string();
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"info"},
           {"ls", "demos"},
           {"reason", "--all"},
           {"label", "000001", "0", "intended"},
           {"export", "decisions"}})
    ExpectRefused(args, path, "no such project file (run `motive import` first)");
}

TEST_F(ProjectFileBadInput, AFolderIsNotAProjectFile) {
  const std::string path = (dir_ / "folder.db").string();
  fs::create_directories(path);
  for (const auto& args : std::vector<std::vector<std::string>>{{"info"}, {"import", (dir_ / "mini").string()}})
    ExpectRefused(args, path, "is a directory, not a project file");
}

TEST_F(ProjectFileBadInput, AnEmptyFileIsNoProjectForAReader) {
  const std::string path = (dir_ / "empty.db").string();
  WriteFile(path, "");
  ExpectRefused({"info"}, path, "empty file, not a motive project file");
  ExpectRefused({"ls", "demos"}, path, "empty file, not a motive project file");
  // Nor for a writer other than import, which would leave a schema in it.
  ExpectRefused({"reason", "--all"}, path, "empty file, not a motive project file");
  ExpectRefused({"label", "000001", "0", "intended"}, path, "empty file, not a motive project file");
  EXPECT_EQ(fs::file_size(path), 0u) << "a failing command wrote into the empty file";
}

TEST_F(ProjectFileBadInput, AnotherSqliteFileIsRefusedNamingItsApplicationId) {
  const std::string path = (dir_ / "foreign.db").string();
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &raw), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(raw, "CREATE TABLE t(x); INSERT INTO t VALUES (1);", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(raw);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"info"}, {"reason", "--all"}, {"import", (dir_ / "mini").string()}})
    ExpectRefused(args, path, "not a motive project file (SQLite application_id 0, expected ");
}

TEST_F(ProjectFileBadInput, ADamagedFileIsNamedAndSaidToBeDamaged) {
  const std::string path = (dir_ / "damaged.db").string();
  ASSERT_EQ(RunInProcess({"import", (dir_ / "mini").string(), "--db", path}).code, 0);
  // The header page intact, every page after it overwritten.
  std::string bytes = ReadFile(path);
  ASSERT_GT(bytes.size(), 8192u);
  for (size_t i = 4096; i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xA5 ^ (i * 131));
  WriteFile(path, bytes);
  for (const auto& args : std::vector<std::vector<std::string>>{{"info"}, {"ls", "demos"}, {"reason", "--all"}}) {
    std::vector<std::string> with_db = args;
    with_db.insert(with_db.end(), {"--db", path});
    const CommandResult r = RunInProcess(with_db);
    EXPECT_EQ(r.code, 1) << args[0] << ": " << r.out << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("error: " + path + ": the project file is damaged or not an SQLite database (restore it from a copy)"),
              std::string::npos)
        << args[0] << ": " << r.err;
    EXPECT_TRUE(ReadFile(path) == bytes) << args[0] << " changed the damaged file";
  }
}

TEST_F(ProjectFileBadInput, AnOldSchemaIsNotMigratedByAReader) {
  const std::string path = (dir_ / "v1.db").string();
  fs::copy_file(fs::path(MOTIVE_SOURCE_DIR) / "tests" / "store" / "fixtures" / "schema_v1.db", path);
  ExpectRefused({"info"}, path, "schema version 1 needs migrating; open it for writing once");
}

// ------------------------------------------------------ the command line

/// The mini bundle imported, a segment added and reasoned: a project with a run.
class CommandBadInput : public testing::SuiteProject<CommandBadInput> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::MakeTempDir("bad_command"));
    testing::WriteMiniBundle(*dir_ / "mini", 2, 30);
    db_ = new std::string((*dir_ / "project.db").string());
    ASSERT_EQ(RunInProcess({"import", (*dir_ / "mini").string(), "--db", *db_}).code, 0);
    const CommandResult added = RunInProcess(
        {"segment", "add", "000001", "--object", "cracker_box", "--start", "4", "--end", "16", "--db", *db_});
    ASSERT_EQ(added.code, 0) << added.err;
    const CommandResult reasoned =
        RunInProcess({"reason", "--all", "--db", *db_, "--set", "planner_iterations=200", "--jobs", "1"});
    ASSERT_EQ(reasoned.code, 0) << reasoned.err;
  }
  void SetUp() override { before_ = ReadFile(*db_); }
  CommandResult Run(std::vector<std::string> args) { return testing::RunInProcessOnDb(std::move(args), *db_); }
  /// Exit 1, one line holding `words`, the project as it was (`plan` has no --db).
  void ExpectRefused(const std::vector<std::string>& args, const std::string& words) {
    const CommandResult r = args[0] == "plan" ? RunInProcess(args) : Run(args);
    EXPECT_EQ(r.code, 1) << args[0] << ": " << r.out << r.err;
    EXPECT_EQ(CountLines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << "want \"" << words << "\" in: " << r.err;
    EXPECT_TRUE(ReadFile(*db_) == before_) << "the project changed after " << args[0];
  }
  /// Exit 2 (a usage error): "motive: WORDS" and the line that points to the
  /// help of `command` (args[0] when empty; none: to the list of commands).
  void ExpectUsageError(const std::vector<std::string>& args, const std::string& words, std::string command = "") {
    const bool has_db = args[0] != "plan" && args[0] != "samples";
    const CommandResult r = has_db ? Run(args) : RunInProcess(args);
    if (command.empty()) command = args[0];
    const std::string help = command == "none" ? "Run 'motive --help' for the list of commands.\n"
                                               : "Run 'motive " + command + " --help' for usage.\n";
    EXPECT_EQ(r.code, 2) << args[0] << ": " << r.out << r.err;
    EXPECT_EQ(r.err, "motive: " + words + "\n" + help);
    EXPECT_TRUE(ReadFile(*db_) == before_) << "the project changed after " << args[0];
  }
  std::string before_;
};

TEST_F(CommandBadInput, UnknownDemosRunsAndMissingNamesAreNamed) {
  ExpectRefused({"ls", "segments", "999999"}, "ls segments: no demo \"999999\" in " + *db_);
  ExpectRefused({"history", "999999"}, "history: no demo \"999999\" in " + *db_);
  ExpectRefused({"explain", "000001", "0", "--run", "99"}, "explain: no run 99 in " + *db_);
  ExpectRefused({"goal", "999999"}, "goal: no demo \"999999\" in " + *db_);
  ExpectRefused({"goal", "000001", "--run", "99"}, "goal: no run 99 in " + *db_);
  ExpectRefused({"export", "decisions", "--run", "99"}, "export decisions: no run 99 in " + *db_);
  ExpectRefused({"export", "goals", "--run", "99"}, "export goals: no run 99 in " + *db_);
  ExpectRefused({"export", "decisions", "--demo", "999999"}, "export: no demo \"999999\" in " + *db_);
  ExpectRefused({"find", "--run", "99"}, "find: no run 99 in " + *db_);
  ExpectRefused({"agreement", "--run", "99"}, "agreement: no run 99 in " + *db_);
  ExpectRefused({"segment", "--demo", "999999"}, "segment: no demo \"999999\" in " + *db_);
}

// A missing argument is a usage error (exit 2), not a failure: nothing about the project is wrong.
TEST_F(CommandBadInput, MissingArgumentsAreUsageErrors) {
  ExpectUsageError({"ls", "segments"}, "ls segments: name a demo (ls segments DEMO)", "ls");
  ExpectUsageError({"explain"},
                   "explain: name the demo and segment (explain DEMO SEGMENT), or choose them with `open` and `seg` "
                   "in the shell");
  ExpectUsageError({"goal"}, "goal: name the demo (goal DEMO), or `open` one in the shell");
  ExpectUsageError({"segment"}, "segment: name a demo (--demo ID) or use --all");
  ExpectUsageError({"reason"}, "reason: name a demo (--demo ID) or use --all");
  ExpectUsageError({"label", "000001", "0", "maybe"},
                   "label: the judgement is intended, unintended or unsure, not \"maybe\"");
  ExpectUsageError({"segment", "nudge", "000001"},
                   "segment nudge: name the demo and segment (segment nudge DEMO SEG), or choose them with `open` and "
                   "`seg` in the shell",
                   "segment nudge");
  ExpectUsageError({"export"}, "export: name the subcommand: atoms, bop, decisions, goals, pddl or video");
  ExpectUsageError({"samples"}, "samples: name the subcommand: kitchen");
}

TEST_F(CommandBadInput, BadParameterAssignmentsAreUsageErrorsNamingTheAssignment) {
  ExpectUsageError({"reason", "--all", "--set", "beta"}, "--set beta: expected NAME=VALUE");
  ExpectUsageError({"reason", "--all", "--set", "beta=big"}, "--set beta=big: parameter beta: 'big' is not a number");
  ExpectUsageError({"reason", "--all", "--set", "beta=nan"},
                   "--set beta=nan: parameter beta = nan is outside its range [0, 10000]");
  ExpectUsageError({"reason", "--all", "--set", "planner_iterations=2.5"},
                   "--set planner_iterations=2.5: parameter planner_iterations takes whole numbers, not 2.5");
  const CommandResult unknown = Run({"segment", "--all", "--set", "seg_bogus=1"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_EQ(unknown.err.rfind("motive: --set seg_bogus=1: unknown parameter seg_bogus (known: ", 0), 0u) << unknown.err;
  ExpectUsageError({"eval", "--set", "beta=-1"}, "--set beta=-1: parameter beta = -1 is outside its range [0, 10000]");
}

TEST_F(CommandBadInput, ExportAndPictureRequestsNameWhatIsMissing) {
  const std::string out = (*dir_ / "out").string();
  ExpectUsageError({"export", "bop", "-o", out}, "export bop: name a demo (export bop DEMO) or use --all",
                   "export bop");
  ExpectRefused({"export", "bop", "999999", "-o", out}, "export bop: no demo \"999999\" in " + *db_);
  WriteFile(*dir_ / "a_file", "x");
  ExpectRefused({"export", "bop", "000001", "-o", (*dir_ / "a_file").string()},
                "export bop: " + (*dir_ / "a_file").string() + ": exists and is not a folder");
  ExpectRefused({"export", "pddl", "000001", "--env", (*dir_ / "none.json").string(), "-o", out},
                "export pddl: " + (*dir_ / "none.json").string() + ": missing (the other kitchen's domain.json)");
  WriteFile(*dir_ / "kitchen.json", testing::MiniDomainJson());
  ExpectRefused({"export", "pddl", "000001", "--env", (*dir_ / "kitchen.json").string(), "--state",
                 (*dir_ / "none.json").string(), "-o", out},
                "export pddl: " + (*dir_ / "none.json").string() + ": missing (the state file)");
  ExpectUsageError({"export", "video", "-o", out + ".mp4"}, "export video: name one demo or --all", "export video");
  ExpectUsageError({"export", "video", "--all"}, "export video: --all needs --out-dir DIR", "export video");
  ExpectUsageError({"export", "video", "--all", "--out-dir", out, "-o", out + ".mp4"},
                   "export video: with --all name --out-dir, not -o", "export video");
  ExpectUsageError({"render", "000001", "-o", out + ".png"}, "render: name a frame (--frame N)");
  ExpectUsageError({"render", "000001", "--frame", "1", "-o", out + ".jpg"},
                   "render: " + out + ".jpg: the picture's name must end in .png");
  ExpectUsageError({"eval", "--methods", ","}, "eval: --methods names no method");
  ExpectUsageError({"eval", "--methods", "oracle"},
                   "eval: unknown method \"oracle\" (known: final-state, task-predicates, rnn, dgm, ours-no-motion, "
                   "ours, or all)");
  ExpectRefused({"eval", "--methods", "final-state"},
                "eval: " + *db_ + " has 1 task(s) with usable demos; the splits need at least two");
  ExpectRefused({"plan", out},
                "plan: " + (fs::path(out) / "domain.pddl").string() + ": missing (write it with `motive export pddl`)");
  ExpectUsageError({"plan", out, "--max-expansions", "0"}, "--max-expansions: must be 1 or more, not 0");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".png"));
  EXPECT_FALSE(fs::exists(out + ".jpg"));
  ExpectUsageError({"samples", "kitchen", "--out", out, "--outliers", "0.5", "--no-video"},
                   "--outliers: must be from 0 to 0.2, not 0.5", "samples kitchen");
  EXPECT_FALSE(fs::exists(out));
}

// Not even --force overwrites the project file a command reads (before, `export
// decisions -o P --force --db P` replaced the project with its own export).
TEST_F(CommandBadInput, NoOutputMayBeTheProjectFileEvenWithForce) {
  const std::string db = *db_;
  struct Case {
    std::vector<std::string> args;
    std::string command;
  };
  const std::vector<Case> cases = {
      {{"export", "decisions", "-o", db, "--force"}, "export decisions"},
      {{"export", "goals", "--format", "csv", "-o", db, "--force"}, "export goals"},
      {{"eval", "-o", db, "--force"}, "eval"},
      {{"eval", "--chart", db, "--force"}, "eval"},
      {{"render", "000001", "--frame", "1", "-o", db, "--force"}, "render"},
      {{"explain", "000001", "0", "--png", db, "--force"}, "explain"},
      {{"export", "video", "000001", "-o", db, "--force"}, "export video"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.command);
    ExpectRefused(c.args,
                  c.command + ": " + db + " is the project file (--db " + db + "); write the output to another file");
  }
  // Named another way (a relative path, a link) it is still the same file.
  const fs::path link = *dir_ / "link.db";
  fs::create_symlink(db, link);
  ExpectRefused({"export", "decisions", "-o", link.string(), "--force"},
                "export decisions: " + link.string() + " is the project file (--db " + db + ")");
  fs::remove(link);
}

// CLI11 read integer options as C literals: "010" was 8 (an edit then moved a
// segment to the wrong frame), "0x10" 16, and an unsigned --seed -1 wrapped to
// 2^64 − 1; now they are decimal, and anything else is a usage error.
TEST_F(CommandBadInput, IntegerOptionsAreDecimal) {
  const fs::path png = *dir_ / "frame.png";
  const CommandResult octal = Run({"render", "000001", "--frame", "010", "-o", png.string()});
  EXPECT_EQ(octal.code, 0) << octal.err;
  EXPECT_NE(octal.err.find("frame 10,"), std::string::npos) << octal.err;
  fs::remove(png);
  ExpectUsageError({"render", "000001", "--frame", "0x10", "-o", png.string()},
                   "--frame: \"0x10\" is not a whole number");
  ExpectUsageError({"render", "000001", "--frame", "ten", "-o", png.string()},
                   "--frame: \"ten\" is not a whole number");
  ExpectUsageError({"render", "000001", "--frame", "-1", "-o", png.string()}, "--frame: must be 0 or more, not -1");
  ExpectUsageError({"explain", "000001", "-1"}, "SEGMENT: must be 0 or more, not -1");
  ExpectUsageError({"reason", "--all", "--seed", "-1"}, "--seed: must be 0 or more, not -1");
  ExpectUsageError({"reason", "--all", "--seed", "18446744073709551616"}, "--seed: 18446744073709551616 is too large");
  ExpectUsageError({"reason", "--all", "--seed", "1e3"}, "--seed: \"1e3\" is not a whole number");
  ExpectUsageError({"find", "--run", "99999999999999999999"}, "--run: 99999999999999999999 is too large");
  EXPECT_FALSE(fs::exists(png));
  // Leading zeros are decimal: 0016 is the frame the segment ends on already
  // (read as octal it was 14, and the edit moved the segment).
  ExpectRefused({"segment", "set", "000001", "0", "--end", "0016"},
                "segment set: demo 000001 segment 0 (cracker_box) already spans frames 4–16");
}

TEST_F(CommandBadInput, UsageErrorsSayWhatIsWrong) {
  ExpectUsageError({"frobnicate"}, "unknown command 'frobnicate'", "none");
  ExpectUsageError({"open", "000001"}, "'open' works only inside the shell (motive shell)", "none");
  ExpectUsageError({"info", "--bogus"}, "unknown option --bogus");
  ExpectUsageError({"info", "extra"}, "unexpected argument 'extra'");
  ExpectUsageError({"goal", "000001", "extra"}, "unexpected argument 'extra' (goal DEMO)");
  ExpectUsageError({"import"}, "DATASET is required");
  ExpectUsageError({"reason", "--all", "--demo", "000001"}, "--demo excludes --all");
  ExpectUsageError({"reason", "--all", "--method", "oracle"},
                   "--method: oracle not in {final-state,task-predicates,rnn,dgm,ours-no-motion,ours}");
  ExpectUsageError({"export", "decisions", "--format", "xml"}, "--format: xml not in {json,csv}", "export decisions");
  ExpectUsageError({"export", "pddl", "000001", "-o", "x"}, "--env is required", "export pddl");
  ExpectUsageError({"segment", "set", "000001", "0", "1", "--end", "3"},
                   "segment set: too many arguments (segment set DEMO SEG)", "segment set");
  // An empty --db opened a temporary SQLite database: the import "succeeded" and kept nothing.
  const CommandResult empty = RunInProcess({"import", (*dir_ / "mini").string(), "--db", ""});
  EXPECT_EQ(empty.code, 2) << empty.out << empty.err;
  EXPECT_EQ(empty.err.rfind("motive: --db: the project file name is empty\n", 0), 0u) << empty.err;
}

TEST_F(CommandBadInput, ShellContextErrorsNameTheLineAndTheScriptGoesOn) {
  std::istringstream script("open 999999\nseg 0\nopen\nopen 000001\nframe 30\nunset beta\nshow nothing\nset beta\n");
  std::ostringstream out, err;
  CommandEnv env;
  env.out = &out;
  env.err = &err;
  EXPECT_EQ(RunShellScript(script, *db_, env), 1);
  EXPECT_EQ(err.str(),
            "line 1: error: open: no demo \"999999\" in " + *db_ +
                "\n"
                "line 2: error: seg: open a demo first (open DEMO)\n"
                "line 3: error: open: open DEMO\n"
                "line 5: error: frame: demo 000001 has frames 0–29, not 30\n"
                "line 6: error: unset: beta is not set in this session\n"
                "line 7: error: show: show params | show context\n"
                "line 8: error: set: set NAME VALUE (a reasoning or segmentation parameter; `show params` lists "
                "them)\n");
  EXPECT_TRUE(ReadFile(*db_) == before_);
}

}  // namespace
}  // namespace motive
