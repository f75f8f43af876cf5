// The orchestrator on the bundled sample apartment (posed frames included):
// every module through the rules backbone, the MLLM backbone and model routing
// against an in-process fake, and what each bad request gets.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <optional>

#include "answer/answer.h"
#include "ego/ego.h"
#include "fake_backbone.h"
#include "wire/wire.h"

namespace {

using graft::Error;
using graft::answer::AnswerRequest;
using graft::answer::Orchestrator;
using graft::answer::testing::FakeBackbone;
using nlohmann::json;

const std::string kSample = std::string(GRAFT_SAMPLE_DIR) + "/apartment/scene.json";

const graft::scene::Scene& sample() {
  static const auto store = [] {
    graft::scene::StoreOptions options;
    options.complete_scene = [](const graft::scene::Scene& s) { return graft::ego::compute_visible_frames(s, {}); };
    return graft::scene::SceneStore::load({kSample}, options);
  }();
  return *store->get("apartment");
}

AnswerRequest ask(const std::string& question, std::vector<std::string> options = {}) {
  AnswerRequest r;
  r.question = question;
  r.options = std::move(options);
  return r;
}

// The reply /v1/answer sends for an answer (without the scene id), which the
// checks below read as a client would.
json reply_of(const Orchestrator& orchestrator, const graft::scene::Scene& scene, const AnswerRequest& request) {
  return graft::wire::to_json(scene, orchestrator.answer(scene, request), true);
}

std::optional<graft::ErrorKind> kind_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.kind();
  } catch (const graft::json_input::InputError&) {
    return graft::ErrorKind::BadArgument;  // a reader's refusal, as the server reads it
  }
  return std::nullopt;
}

const std::string kRoute =
    "You are a robot beginning at the sofa and facing the tv. You want to navigate to the "
    "refrigerator. You will perform the following actions (Note: for each [please fill in], choose "
    "either 'turn back,' 'turn left,' or 'turn right.'): 1. Go forward until the bookshelf. 2. "
    "[please fill in] 3. Go forward until the refrigerator. You have reached the final destination.";

class OrchestratorTest : public ::testing::Test {
 protected:
  std::shared_ptr<FakeBackbone> model_ = std::make_shared<FakeBackbone>();
  Orchestrator rules_only_{{}, nullptr, nullptr};
  Orchestrator with_model_{{}, model_, graft::wire::model_formats()};
};

TEST_F(OrchestratorTest, RulesAnswerMetricQuestionsWithTheTools) {
  const auto& s = sample();
  auto count = reply_of(rules_only_, s, ask("How many chair(s) are in this room?"));
  EXPECT_EQ(count["module"], "tools");
  EXPECT_EQ(count["family"], "object_counting");
  EXPECT_FALSE(count["needs_model"].get<bool>());
  EXPECT_EQ(count["answer"], 5);
  EXPECT_EQ(count["evidence"]["call"]["name"], "count");

  // The numbers below are worked from data/sample/apartment/scene.json by hand.
  // The bed's extents are 1.6 x 2.0 x 0.55 m: 200 cm at its longest.
  auto size = reply_of(rules_only_,
      s, ask("What is the length of the longest dimension (length, width, or height) of the bed, "
             "measured in centimeters?"));
  EXPECT_NEAR(size["answer"].get<double>(), 200.0, 1e-9);

  // The sofa (centre x 0.5, 0.9 m deep once turned) spans x 0.05..0.95; the tv
  // (centre x 5.8, 0.08 m deep once turned) spans x 5.76..5.84; their y and z
  // ranges overlap, so the gap is 5.76 - 0.95 = 4.81 m.
  auto distance = reply_of(rules_only_,
      s, ask("Measuring from the closest point of each object, what is the distance between the "
             "sofa and the tv (in meters)?"));
  EXPECT_NEAR(distance["answer"].get<double>(), 4.81, 1e-9);

  // Living 6 x 5.5 + bedroom 4 x 3.6 + hallway 2 x 1.9 + bathroom 2 x 1.9 = 55 m^2.
  auto room = reply_of(rules_only_, s, ask("What is the size of this room (in square meters)?"));
  EXPECT_NEAR(room["answer"].get<double>(), 55.0, 1e-9);

  auto rel = reply_of(rules_only_,
      s, ask("Measuring from the closest point of each object, which of these objects (tv, stove, "
             "bed, toilet) is the closest to the refrigerator?",
             {"A. tv", "B. stove", "C. bed", "D. toilet"}));
  EXPECT_EQ(rel["answer"], "B");
  EXPECT_EQ(rel["answer_text"], "B. stove");
}

TEST_F(OrchestratorTest, RulesAnswerRelativeDirectionFromTheBev) {
  // Standing at the sofa facing the tv (+x); the stove is ahead and to the left.
  auto hard = reply_of(rules_only_,
      sample(), ask("If I am standing by the sofa and facing the tv, is the stove to my front-left, "
                    "front-right, back-left, or back-right?",
                    {"A. back-right", "B. front-right", "C. front-left", "D. back-left"}));
  EXPECT_EQ(hard["module"], "bev");
  EXPECT_EQ(hard["answer"], "C");
  EXPECT_EQ(hard["evidence"]["images"], 1);
  EXPECT_EQ(hard["evidence"]["result"]["reading"]["hard"], "front-left");
  auto medium = reply_of(rules_only_,
      sample(), ask("If I am standing by the sofa and facing the tv, is the stove to my left, right, "
                    "or back?",
                    {"A. right", "B. left", "C. back"}));
  EXPECT_EQ(medium["answer"], "B");
}

TEST_F(OrchestratorTest, RulesAnswerRouteTurnsWhenEveryLandmarkResolves) {
  auto route = reply_of(rules_only_, sample(), ask(kRoute, {"A. Turn Left", "B. Turn Back", "C. Turn Right"}));
  EXPECT_EQ(route["module"], "bev");
  EXPECT_EQ(route["family"], "route_planning");
  EXPECT_FALSE(route["needs_model"].get<bool>()) << route["evidence"].dump(2);
  EXPECT_EQ(route["answer"], "B");
}

TEST_F(OrchestratorTest, RouteWithAnAbsentLandmarkNeedsAModel) {
  const std::string question =
      "You are a robot beginning at the sofa and facing the tv. You want to navigate to the "
      "refrigerator. You will perform the following actions (Note: for each [please fill in], "
      "choose either 'turn back,' 'turn left,' or 'turn right.'): 1. Go forward until the piano. 2. "
      "[please fill in] 3. Go forward until the refrigerator. You have reached the final destination.";
  auto route = reply_of(rules_only_, sample(), ask(question, {"A. Turn Left", "B. Turn Back", "C. Turn Right"}));
  EXPECT_TRUE(route["needs_model"].get<bool>());
  EXPECT_TRUE(route["answer"].is_null());
  EXPECT_NE(route["needs_model_reason"].get<std::string>().find("not in the scene graph"), std::string::npos);
}

// The sample walk starts in the living room looking straight at the sofa
// (frame 0), turns to the kitchen corner and the refrigerator (near frame 50),
// walks the hallway facing the bathroom and the toilet (from about frame 90),
// and only then turns into the bedroom towards the bed.
TEST_F(OrchestratorTest, RulesAnswerAppearanceOrderFromTheFrames) {
  auto result = reply_of(rules_only_,
      sample(), ask("What will be the first-time appearance order of the following categories in the "
                    "video: bed, refrigerator, toilet, sofa?",
                    {"A. bed, toilet, refrigerator, sofa", "B. refrigerator, toilet, bed, sofa",
                     "C. sofa, refrigerator, toilet, bed"}));
  EXPECT_EQ(result["module"], "ego");
  EXPECT_EQ(result["answer"], "C");
}

TEST_F(OrchestratorTest, VisualQuestionsNeedAModelAndCarryTheBestFrames) {
  auto result = reply_of(rules_only_, sample(), ask("What color is the sofa?"));
  EXPECT_EQ(result["family"], "visual_attribute");
  EXPECT_EQ(result["module"], "ego");
  EXPECT_TRUE(result["needs_model"].get<bool>());
  EXPECT_EQ(result["evidence"]["images"], 2);  // Table A1: k = 2
  EXPECT_FALSE(result["evidence"]["result"]["fallback"].get<bool>());
}

TEST_F(OrchestratorTest, MllmBackboneGetsTheEvidenceAndItsReplyIsNormalised) {
  model_->script_text("The answer is **C**.");
  auto result = reply_of(with_model_, 
      sample(), [] {
        auto r = ask("If I am standing by the sofa and facing the tv, is the stove to my front-left, "
                     "front-right, back-left, or back-right?",
                     {"A. back-right", "B. front-right", "C. front-left", "D. back-left"});
        r.backbone = "mllm";
        return r;
      }());
  EXPECT_EQ(result["answer"], "C");
  EXPECT_EQ(result["backbone"], "mllm");
  EXPECT_EQ(result["model"]["raw_reply"], "The answer is **C**.");
  ASSERT_EQ(model_->requests().size(), 1u);
  const auto& sent = model_->requests()[0].messages.back();
  EXPECT_NE(sent.text.find("dashed dark-blue arrow"), std::string::npos);  // the paper's instruction
  EXPECT_NE(sent.text.find("stove"), std::string::npos);
  EXPECT_NE(sent.text.find("C. front-left"), std::string::npos);
  ASSERT_EQ(sent.images.size(), 1u);
  EXPECT_EQ(sent.images[0].mime, "image/png");
  const cv::Mat png = cv::imdecode(std::vector<uchar>(sent.images[0].bytes.begin(), sent.images[0].bytes.end()),
                                   cv::IMREAD_COLOR);
  EXPECT_EQ(png.cols, 640);
  EXPECT_EQ(png.rows, 480);
}

TEST_F(OrchestratorTest, MllmBackboneSendsDecodableFramesForVisualQuestions) {
  model_->script_text("red");
  auto r = ask("What color is the sofa?");
  r.backbone = "mllm";
  r.k = 3;
  auto result = reply_of(with_model_, sample(), r);
  EXPECT_EQ(result["answer"], "red");
  const auto& sent = model_->requests().back().messages.back();
  // The sofa is seen from two stretches of the walk: de-duplication keeps one frame each.
  ASSERT_EQ(sent.images.size(), result["evidence"]["result"]["frames"].size());
  ASSERT_EQ(sent.images.size(), 2u);
  for (const auto& image : sent.images) {
    const cv::Mat m = cv::imdecode(std::vector<uchar>(image.bytes.begin(), image.bytes.end()), cv::IMREAD_COLOR);
    EXPECT_FALSE(m.empty());
  }
}

TEST_F(OrchestratorTest, ModelRoutingExecutesExactlyOneChosenCall) {
  model_->script_call("distance", {{"class_a", "sofa"}, {"class_b", "tv"}});
  model_->script_text("about 4.2 meters");
  auto r = ask("Measuring from the closest point of each object, what is the distance between the "
               "sofa and the tv (in meters)?");
  r.routing = "model";
  r.backbone = "mllm";
  auto result = reply_of(with_model_, sample(), r);
  EXPECT_EQ(result["module"], "tools");
  EXPECT_DOUBLE_EQ(result["answer"].get<double>(), 4.2);
  EXPECT_EQ(result["model"]["routing_call"]["name"], "distance");
  ASSERT_EQ(model_->requests().size(), 2u);
  // The first turn offers every module; the second echoes the call and its result.
  const json offered = json::parse(model_->requests()[0].tools);
  std::set<std::string> names;
  for (const auto& t : offered) names.insert(t["function"]["name"].get<std::string>());
  EXPECT_TRUE(names.count("count") && names.count("bev_relative_direction") && names.count("ego_frames"));
  const auto& second = model_->requests()[1].messages;
  ASSERT_GE(second.size(), 3u);
  EXPECT_EQ(second[1].role, "assistant");
  EXPECT_EQ(second[1].tool_calls.at(0).name, "distance");
  EXPECT_EQ(second[2].role, "tool");
  EXPECT_NE(second[2].text.find("\"distance\""), std::string::npos);
}

TEST_F(OrchestratorTest, ModelRoutingWithRulesBackboneAnswersDeterministically) {
  model_->script_call("count", {{"class", "chairs"}});
  auto r = ask("How many chair(s) are in this room?");
  r.routing = "model";
  auto result = reply_of(with_model_, sample(), r);
  EXPECT_EQ(result["answer"], 5);
  EXPECT_EQ(model_->requests().size(), 1u);
}

// The rules backbone reads the result of the call that was made: a tool the
// family does not ask for (a size for a count) determines nothing, so it says
// so instead of reading a count out of a size.
TEST_F(OrchestratorTest, ModelRoutedCallOfAnotherKindNeedsAModel) {
  model_->script_call("size", {{"class", "sofa"}});
  auto r = ask("How many chair(s) are in this room?");
  r.routing = "model";
  auto result = reply_of(with_model_, sample(), r);
  EXPECT_TRUE(result["needs_model"].get<bool>());
  EXPECT_TRUE(result["answer"].is_null());
  EXPECT_EQ(result["needs_model_reason"], "the 'size' evidence does not determine a object_counting answer");
  EXPECT_EQ(result["evidence"]["result"]["label"], "sofa");  // the size the model asked for, as the reply shows it
}

// A call the model chose with bad arguments is the model's fault: a 502 that
// names the argument's JSON pointer, never a 400 blaming the client.
TEST_F(OrchestratorTest, ModelCallsWithBadArgumentsAreUpstreamErrors) {
  auto upstream = [&](const std::string& name, const json& arguments) {
    model_->script_call(name, arguments);
    auto r = ask("How many chair(s) are in this room?");
    r.routing = "model";
    try {
      reply_of(with_model_, sample(), r);
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), graft::ErrorKind::Upstream) << e.what();
      EXPECT_EQ(graft::wire::to_json(e.details())["call"]["name"], name);
      return std::make_pair(std::string(e.what()), graft::wire::to_json(e.details()).value("field", std::string()));
    }
    ADD_FAILURE() << "answered";
    return std::make_pair(std::string(), std::string());
  };
  auto [k_message, k_field] = upstream("ego_frames", {{"classes", {"sofa"}}, {"k", 4294967301LL}});
  EXPECT_EQ(k_field, "/k");
  EXPECT_NE(k_message.find("got 4294967301"), std::string::npos) << k_message;
  auto [class_message, class_field] = upstream("count", {{"class", 7}});
  EXPECT_EQ(class_field, "/class");
  EXPECT_NE(class_message.find("the model's call 'count' failed: tool 'count': /class: must be a non-empty string"),
            std::string::npos)
      << class_message;
  auto [mode_message, mode_field] =
      upstream("bev_route", {{"start", "sofa"}, {"facing", "tv"}, {"target", "stove"}, {"facing_mode", "up"}});
  EXPECT_EQ(mode_field, "/facing_mode");
  auto [params_message, params_field] = upstream("appearance_order", {{"classes", {"sofa"}}, {"params", {{"fov", 1}}}});
  EXPECT_EQ(params_field, "/params/fov");
}

TEST_F(OrchestratorTest, BaselinesAndAblationsUseTheirOwnEvidence) {
  model_->script_text("5");
  auto graph = ask("How many chair(s) are in this room?");
  graph.method = "serialized_graph";
  graph.backbone = "mllm";
  auto result = reply_of(with_model_, sample(), graph);
  EXPECT_EQ(result["module"], "serialized_graph");
  EXPECT_EQ(result["answer"], 5.0);
  EXPECT_NE(model_->requests().back().messages.back().text.find("\"chair_5\""), std::string::npos);

  model_->script_text("3");
  auto video = ask("How many chair(s) are in this room?");
  video.method = "video";
  video.backbone = "mllm";
  video.k = 4;
  result = reply_of(with_model_, sample(), video);
  EXPECT_EQ(result["module"], "video");
  EXPECT_EQ(model_->requests().back().messages.back().images.size(), 4u);

  auto forced = ask("How many chair(s) are in this room?");
  forced.method = "bev";
  EXPECT_EQ(kind_of([&] { reply_of(rules_only_, sample(), forced); }), graft::ErrorKind::Unparseable);  // one object: no view
  forced.question = "Measuring from the closest point of each object, what is the distance between "
                    "the sofa and the tv (in meters)?";
  result = reply_of(rules_only_, sample(), forced);
  EXPECT_EQ(result["module"], "bev");
  EXPECT_TRUE(result["needs_model"].get<bool>());  // a view does not determine a metric answer
}

TEST_F(OrchestratorTest, BadRequestsGetClearErrors) {
  auto r = ask("How many chair(s) are in this room?");
  r.backbone = "gpt";
  EXPECT_EQ(kind_of([&] { reply_of(rules_only_, sample(), r); }), graft::ErrorKind::BadArgument);
  r = ask("How many chair(s) are in this room?");
  r.backbone = "mllm";
  EXPECT_EQ(kind_of([&] { reply_of(rules_only_, sample(), r); }), graft::ErrorKind::BadArgument);  // no model configured
  r = ask("How many chair(s) are in this room?");
  r.method = "telepathy";
  EXPECT_EQ(kind_of([&] { reply_of(rules_only_, sample(), r); }), graft::ErrorKind::BadArgument);
  r = ask("What color is the sofa?");
  r.k = 0;
  EXPECT_EQ(kind_of([&] { reply_of(rules_only_, sample(), r); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { reply_of(rules_only_, sample(), ask("")); }), graft::ErrorKind::BadArgument);
  EXPECT_EQ(kind_of([&] { reply_of(rules_only_, sample(), ask("purple monkey dishwasher")); }), graft::ErrorKind::Unparseable);
}

TEST_F(OrchestratorTest, ModelFailuresPropagateWithTheirStatus) {
  model_->script_error(Error(graft::ErrorKind::UpstreamTimeout, "model at http://x timed out"));
  auto r = ask("What color is the sofa?");
  r.backbone = "mllm";
  EXPECT_EQ(kind_of([&] { reply_of(with_model_, sample(), r); }), graft::ErrorKind::UpstreamTimeout);
  model_->script_text("I would rather not say");
  r.routing = "model";
  EXPECT_EQ(kind_of([&] { reply_of(with_model_, sample(), r); }), graft::ErrorKind::Upstream);  // chose no module
  model_->script_call("teleport", json::object());
  EXPECT_EQ(kind_of([&] { reply_of(with_model_, sample(), r); }), graft::ErrorKind::Upstream);  // unusable call
  model_->script_call("count", {{"class", "unicorn"}});
  EXPECT_EQ(kind_of([&] { reply_of(with_model_, sample(), r); }), graft::ErrorKind::Upstream);
}

}  // namespace

namespace {

// A model-backed answer takes its place at the model before gathering
// evidence: refused there, it reads no frame image and renders nothing, and
// the refusal's status (429) is what the caller gets.
TEST_F(OrchestratorTest, AModelThatCannotTakeTheAnswerRefusesItBeforeAnyEvidence) {
  int images_read = 0;
  const graft::answer::ImageReader counting = [&images_read](const graft::scene::Scene& scene,
                                                             const graft::scene::Frame& frame) {
    ++images_read;
    return graft::answer::file_image_reader()(scene, frame);
  };
  const Orchestrator orchestrator({}, model_, graft::wire::model_formats(), counting);
  auto visual = ask("What color is the sofa?");
  visual.backbone = "mllm";
  model_->script_text("red");
  reply_of(orchestrator, sample(), visual);  // not saturated yet: gathers its frames
  ASSERT_GT(images_read, 0);
  const int read_before = images_read;
  const size_t calls_before = model_->requests().size();

  model_->script_text("red");  // would be the reply, were the answer admitted
  model_->refuse_admission(Error(graft::ErrorKind::RateLimited, "every model place is taken"));
  EXPECT_EQ(kind_of([&] { reply_of(orchestrator, sample(), visual); }), graft::ErrorKind::RateLimited);
  EXPECT_EQ(images_read, read_before) << "no frame was read for a refused answer";
  EXPECT_EQ(model_->requests().size(), calls_before) << "a refused answer never reaches the model";
}

// One admission per answer, held across both of its model calls (routing and
// the final answer); answers that use no model take none.
TEST_F(OrchestratorTest, OneAdmissionCoversAnAnswersModelCallsAndRulesAnswersTakeNone) {
  model_->script_call("count", {{"class", "chair"}});
  model_->script_text("4");
  auto routed = ask("How many chair(s) are in this room?");
  routed.backbone = "mllm";
  routed.routing = "model";
  reply_of(with_model_, sample(), routed);
  EXPECT_EQ(model_->admissions(), 1);
  EXPECT_EQ(model_->calls_inside_admission(), (std::vector<bool>{true, true}));

  reply_of(with_model_, sample(), ask("How many chair(s) are in this room?"));
  EXPECT_EQ(model_->admissions(), 1) << "the rules backbone with rules routing needs no model place";
}

}  // namespace
