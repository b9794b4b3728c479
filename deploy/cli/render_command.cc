#include "deploy/cli/render_command.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/env/render/offscreen_renderer.h"
#include "common/episode/episode_runner.h"
#include "common/episode/evaluation.h"
#include "common/util/args.h"
#include "common/util/log.h"
#include "common/util/text.h"
#include "deploy/cli/actor_on_task.h"
#include "deploy/cli/video_writer.h"

namespace lcerl {
namespace {

constexpr const char* kProgram = "lcerl render";

std::string OneDecimal(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  return buf;
}

}  // namespace

int RunRenderCommand(int argc, char** argv) {
  ActorOnTaskArgs args;
  std::string out, log_level = "warn";
  int64_t seed = 0, episodes = 1, width = 640, height = 480, fps = 30, frame_every = 0, max_steps = 0;
  ArgParser p(kProgram,
              "A video of a saved actor's noise-free episodes (those of `lcerl eval` with the same --seed), rendered\n"
              "offscreen by MuJoCo (no display or GPU needed) with a camera that follows the torso, and the return\n"
              "so far, the step and the episode in the corner. H.264 MP4, GIF, or a PNG still of the last frame,\n"
              "by --out's extension. A frame every --frame-every steps and at each episode's end; the JSON line's\n"
              "returns are the whole episodes', also when --max-steps ends the video early.");
  p.AddString("actor", &args.actor_path, "actor file (final_actor.pb)");
  p.AddString("task", &args.task, "task name (lcerl-env list); default with --config: its task.name");
  p.AddString("config", &args.config_path, "the run's config.pbtxt: its task and task options");
  p.AddRepeated("set", &args.overrides, "override one config field, a.b.c=VALUE");
  p.AddString("out", &out, "the video file: .mp4 (H.264) or .gif; or .png, a still of the last frame");
  p.AddInt("seed", &seed, "seed of the episodes' resets, as lcerl eval's");
  p.AddInt("episodes", &episodes, "episodes, one after another");
  p.AddInt("width", &width, "pixels");
  p.AddInt("height", &height, "pixels");
  p.AddInt("fps", &fps, "frames per second of the video");
  p.AddInt("frame-every", &frame_every, "env steps per frame (default: real time at --fps)");
  p.AddInt("max-steps", &max_steps, "end the video after this many env steps (0: when the episodes end)");
  p.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (auto exit_code = ParseCommandLine(p, kProgram, argc, argv, 2)) return *exit_code;
  if (args.actor_path.empty()) return UsageError(kProgram, Status::InvalidArgument("--actor is required"));
  if (args.task.empty() && args.config_path.empty())
    return UsageError(kProgram, Status::InvalidArgument("--task (or --config) is required"));
  if (out.empty()) return UsageError(kProgram, Status::InvalidArgument("--out FILE.mp4|FILE.gif is required"));
  if (episodes < 1 || episodes > 1000) return UsageError(kProgram, Status::InvalidArgument("--episodes must be in 1..1000"));
  if (seed < 0) return UsageError(kProgram, Status::InvalidArgument("--seed must be >= 0"));
  if (frame_every < 0)
    return UsageError(kProgram, Status::InvalidArgument("--frame-every must be >= 1 (or 0: real time at --fps)"));
  if (max_steps < 0) return UsageError(kProgram, Status::InvalidArgument("--max-steps must be >= 0"));
  if (fps < 1 || fps > 240) return UsageError(kProgram, Status::InvalidArgument("--fps must be in 1..240"));
  if (width < 16 || width > 4096 || height < 16 || height > 4096)
    return UsageError(kProgram, Status::InvalidArgument("--width and --height must be in 16..4096"));
  if (Status s = VideoWriter::CheckSettings(out, static_cast<int>(width), static_cast<int>(height),
                                            static_cast<int>(fps));
      !s.ok())
    return UsageError(kProgram, s);
  if (Status s = InitLogging("render", log_level); !s.ok()) return UsageError(kProgram, s);

  auto opened = OpenActorOnTask(args);
  if (!opened.ok()) {
    if (IsActorFileError(opened.status())) return spdlog::error("{}", opened.status().ToString()), 1;
    return UsageError(kProgram, opened.status());
  }
  env::Env& env = *opened->env;
  const env::TaskSpec& spec = env.spec();
  auto renderer = env::OffscreenRenderer::Create(env, {static_cast<int>(width), static_cast<int>(height)});
  if (!renderer.ok()) {
    if (renderer.status().code() == Status::Code::kInvalidArgument) return UsageError(kProgram, renderer.status());
    return spdlog::error("{}", renderer.status().ToString()), 1;
  }
  auto video = VideoWriter::Open(out, static_cast<int>(width), static_cast<int>(height), static_cast<int>(fps));
  if (!video.ok()) return spdlog::error("{}", video.status().ToString()), 1;
  // Real time: the task's steps per second over the video's frames per second.
  if (frame_every == 0) frame_every = std::max<int64_t>(1, std::lround(1.0 / (spec.dt * fps)));

  episode::ActorPolicy actor_policy(opened->actor.shape, opened->actor.params.data(), spec);
  const episode::Policy policy = [&actor_policy](const float* obs, float* action) { actor_policy(obs, action); };
  double episode_return = 0;
  int64_t steps = 0, rendered_steps = 0;
  std::vector<uint8_t> frame;
  Status failed;
  const episode::EvalObserver observe = [&](const episode::EvalStep& s) {
    if (s.step == 0) episode_return = 0;
    episode_return += s.result->reward;
    ++steps;
    if (!failed.ok() || (max_steps > 0 && steps > max_steps)) return;
    rendered_steps = steps;
    // Every K-th step, and the step that ends an episode (the fall is what a viewer wants to see).
    if ((s.step + 1) % frame_every != 0 && !s.result->done() && !(max_steps > 0 && steps == max_steps)) return;
    const std::string labels = "return\nstep\nepisode";
    const std::string values = OneDecimal(episode_return) + "\n" + std::to_string(s.step + 1) + "\n" +
                               std::to_string(s.episode + 1) + " of " + std::to_string(episodes);
    if (Status r = (*renderer)->Render(env, labels, values, &frame); !r.ok()) failed = r;
    else if (Status w = (*video)->AddFrame(frame); !w.ok()) failed = w;
  };
  const episode::EvalResult result =
      episode::EvaluatePolicy(env, policy, static_cast<uint64_t>(seed), static_cast<int>(episodes), observe);
  if (failed.ok()) failed = (*video)->Close();
  if (!failed.ok()) return spdlog::error("{}", failed.ToString()), 1;
  if ((*video)->frames() == 0)  // cannot happen: the last step rendered is always a frame; kept as the contract
    return spdlog::error("{}: no frame was rendered", out), 1;
  // The returns are the whole episodes' (as lcerl eval reports them), also where --max-steps cut the video short.
  std::string returns;
  for (double r : result.returns) returns += (returns.empty() ? "" : ",") + NumberText(r);
  std::printf("{\"out\":%s,\"task\":\"%s\",\"frames\":%lld,\"width\":%lld,\"height\":%lld,\"fps\":%lld,"
              "\"frame_every\":%lld,\"rendered_steps\":%lld,\"env_steps\":%lld,\"returns\":[%s]}\n",
              JsonString(out).c_str(), spec.name.c_str(), static_cast<long long>((*video)->frames()),
              static_cast<long long>(width), static_cast<long long>(height), static_cast<long long>(fps),
              static_cast<long long>(frame_every), static_cast<long long>(rendered_steps),
              static_cast<long long>(result.env_steps), returns.c_str());
  return 0;
}

}  // namespace lcerl
