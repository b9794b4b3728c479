// `lcerl render --actor FILE --task T [--config RUN/config.pbtxt] [--seed S] [--episodes E] --out FILE.mp4|.gif
// [--width W] [--height H] [--fps F] [--frame-every K] [--max-steps N]`: a video of a saved actor's noise-free
// episodes, drawn offscreen by MuJoCo's renderer (EGL on Mesa, no display or GPU; common/env/render) and encoded
// by FFmpeg's libraries (H.264 MP4 or GIF; video_writer.h). The episodes are `lcerl eval`'s with the same --seed,
// so the video shows the return eval reports; each frame shows the return so far, the step and the episode.
// One frame every K env steps (default: real time at --fps); --max-steps ends the video early. Prints one JSON
// line (frames, size, fps, returns). Exit codes as every lcerl command: 0, 2 for bad usage (a task with no
// scene, such as MEMG-v0, included), 1 at run time. Not thread-safe.
#pragma once

namespace lcerl {

// argv as given to `lcerl`: argv[1] == "render".
int RunRenderCommand(int argc, char** argv);

}  // namespace lcerl
