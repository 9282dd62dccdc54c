#include <adaptrace/render/renderer.h>
#include <adaptrace/report/stats.h>
#include <adaptrace/scene/builtin_scenes.h>
#include <adaptrace/util/effect_timer.h>
#include <gtest/gtest.h>

#include <thread>

namespace adaptrace {
namespace {

constexpr uint32_t kAaBit = EffectTimer::Bit(Effect::kAa);
constexpr uint32_t kShadowBit = EffectTimer::Bit(Effect::kShadows);
constexpr int kAa = static_cast<int>(Effect::kAa);
constexpr int kShadows = static_cast<int>(Effect::kShadows);
constexpr int kGlossy = static_cast<int>(Effect::kGlossy);

void Spin(std::chrono::microseconds duration) {
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
  }
}

TEST(EffectTimer, NestedTimeIsTakenOutOfTheOuterSelfTime) {
  EffectTicks ticks;
  SetThreadEffectTicks(&ticks);
  {
    const EffectTimer outer(kAaBit);
    Spin(std::chrono::microseconds(200));
    for (int i = 0; i < 3; ++i) {
      const EffectTimer inner(kShadowBit);
      Spin(std::chrono::microseconds(100));
    }
  }
  SetThreadEffectTicks(nullptr);
  EXPECT_GT(ticks.total[kShadows], 0u);
  EXPECT_EQ(ticks.self[kShadows], ticks.total[kShadows]);  // nothing ran inside the shadows
  // The outer timer's own time plus everything nested in it is its total, to the tick.
  EXPECT_EQ(ticks.self[kAa] + ticks.total[kShadows], ticks.total[kAa]);
  EXPECT_GT(ticks.self[kAa], 0u);
}

TEST(EffectTimer, OneTimerCanChargeSeveralEffects) {
  EffectTicks ticks;
  SetThreadEffectTicks(&ticks);
  {
    const EffectTimer pixel(kAaBit | EffectTimer::Bit(Effect::kMotion));
    Spin(std::chrono::microseconds(50));
  }
  SetThreadEffectTicks(nullptr);
  EXPECT_GT(ticks.total[kAa], 0u);
  EXPECT_EQ(ticks.total[static_cast<int>(Effect::kMotion)], ticks.total[kAa]);
  EXPECT_EQ(ticks.total[static_cast<int>(Effect::kDof)], 0u);
}

TEST(EffectTimer, RecordsNothingWithoutASink) {
  EffectTicks ticks;
  SetThreadEffectTicks(&ticks);
  SetThreadEffectTicks(nullptr);
  { const EffectTimer timer(kAaBit); }
  EXPECT_EQ(ticks.total[kAa], 0u);
}

TEST(EffectTimer, TickClockConvertsToSecondsOfSteadyClock) {
  const TickClock clock;
  const uint64_t start = ReadTicks();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EffectTicks ticks;
  ticks.total[kAa] = ReadTicks() - start;
  const double seconds = clock.ToSeconds(ticks).total[kAa];
  EXPECT_GT(seconds, 0.045);
  EXPECT_LT(seconds, 0.5);  // generous: the machine is shared
}

RenderResult RenderFig(const char* name, RenderSettings settings, int threads) {
  SceneDescription description = MakeBuiltinScene(name);
  description.image = {48, 36};
  const Scene scene(description);
  RenderOptions options;
  options.settings = settings;
  options.threads = threads;
  return Render(scene, options);
}

TEST(EffectTimer, RenderChargesEachEffectThatIsOnAndNestsShadowsInThePixels) {
  RenderSettings settings;  // only aa and shadows on, whatever the scene's own settings
  settings.aa = {Method::kUniform, 4};
  settings.shadows = {Method::kUniform, 8};
  settings.glossy.method = Method::kBaseline;
  for (int threads : {1, 2}) {
    const RenderResult result = RenderFig("default", settings, threads);
    const EffectSeconds& t = result.effect_seconds;
    EXPECT_GT(t.total[kAa], 0);
    EXPECT_GT(t.total[kShadows], 0);
    EXPECT_EQ(t.total[kGlossy], 0);  // off: not timed
    // Shadows run only inside pixels here, so aa's self time plus the shadows' is aa's.
    EXPECT_NEAR(t.self[kAa] + t.total[kShadows], t.total[kAa], 1e-6 * t.total[kAa]);
    // Thread time in the pixels is at most the threads' wall time.
    EXPECT_LE(t.total[kAa], result.seconds * threads * 1.01);
  }
}

TEST(EffectTimer, StatsGiveEachEffectsTimeNextToItsCounts) {
  SceneDescription description = MakeBuiltinScene("default");
  description.image = {32, 24};
  RenderOptions options;
  options.settings = RenderSettings{};  // only aa on, whatever the scene's own settings
  options.settings.aa = {Method::kTum, 16};
  options.threads = 2;
  const Scene scene(description);
  const RenderResult result = Render(scene, options);
  const nlohmann::json stats = RenderStatsJson(description, options, result);
  const nlohmann::json& aa = stats["effects"]["aa"];
  ASSERT_TRUE(aa.contains("time_s"));
  ASSERT_TRUE(aa.contains("self_time_s"));
  EXPECT_GT(aa["time_s"].get<double>(), 0);
  EXPECT_LE(aa["self_time_s"].get<double>(), aa["time_s"].get<double>());
  // Spread over the threads, the pixels' time is at most the render's wall time.
  EXPECT_LE(aa["time_s"].get<double>(), stats["time_s"].get<double>() * 1.01);
  EXPECT_NE(RenderSummary(options, result).find(" s self)"), std::string::npos);
}

}  // namespace
}  // namespace adaptrace
