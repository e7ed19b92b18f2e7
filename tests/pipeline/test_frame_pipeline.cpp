// The frame pipeline of `run` (app/pipeline/frame_pipeline): engine thread -> render thread ->
// PNG writer thread through bounded queues. Every submitted frame is written (none
// dropped, even with a queue of 1), in order, and a failing stage stops the pipeline
// with its error instead of hanging. Runs under ThreadSanitizer too (scripts/test.sh).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "app/pipeline/frame_pipeline.hpp"
#include "engine/simulation.hpp"
#include "render/image.hpp"
#include "tests/support/scenes.hpp"

using namespace magchain;
namespace fs = std::filesystem;

namespace {

RenderSettings small_fig4() {
  RenderSettings s;
  s.width = 96;
  s.height = 64;
  s.view = "fig4";
  return s;
}

}  // namespace

TEST(FramePipeline, EveryFrameIsWrittenInOrderThroughQueuesOfOne) {
  const fs::path dir = fs::temp_directory_path() / ("magchain_frame_pipeline_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto sim = make_simulation(scenes::paper_chain(7, 1.6, 0.5));
  FramePipeline pipeline(small_fig4(), dir.string(), 1);
  pipeline.wait_ready();
  const int frames = 6;
  for (int k = 0; k < frames; ++k) {
    for (int s = 0; s < 200; ++s) sim->step();
    FrameJob job;
    job.index = k;
    job.snapshot = sim->snapshot();
    job.info.omega_c = sim->setup().omega_c_eq27;
    job.history = {{sim->state().t, 0.1 * k}};
    ASSERT_TRUE(pipeline.submit(std::move(job)));
  }
  const FramePipelineStats st = pipeline.finish();
  EXPECT_EQ(st.frames, frames);
  Image previous;
  for (int k = 0; k < frames; ++k) {
    const fs::path f = dir / frame_file_name(k);
    ASSERT_TRUE(fs::exists(f)) << f;
    const Image img = read_png(f.string());
    EXPECT_EQ(img.width, 96);
    if (k > 0) {
      EXPECT_NE(img.rgba, previous.rgba) << "frame " << k << " repeats the one before";
    }
    previous = img;
  }
  fs::remove_all(dir);
}

TEST(FramePipeline, AWriterThatFailsStopsThePipelineWithItsError) {
  auto sim = make_simulation(scenes::paper_chain(5, 1.6, 0.5));
  FramePipeline pipeline(small_fig4(), "/nonexistent/magchain/frames", 1);
  pipeline.wait_ready();
  bool refused = false;
  for (int k = 0; k < 50 && !refused; ++k) {
    FrameJob job;
    job.index = k;
    job.snapshot = sim->snapshot();
    refused = !pipeline.submit(std::move(job));
  }
  EXPECT_TRUE(refused) << "the pipeline kept taking frames it cannot write";
  EXPECT_THROW(pipeline.finish(), std::runtime_error);
}
