// The output of Algorithm 1 (lines 37-38, spec step 3): the better of the RL actor and the best-fitness actor of
// the last E, judged by fresh final_eval_episodes-episode evaluations (not the stored fitness). Ties keep the RL
// actor. Pure function; thread-safe.
#pragma once

namespace lcerl::coordinator {

enum class OutputActor { kRlActor, kBestElite };

// has_elite: whether any generation ran (otherwise the RL actor is the output).
OutputActor ChooseOutput(double rl_return, bool has_elite, double best_elite_return);

const char* OutputActorName(OutputActor actor);  // "rl_actor" | "best_elite"

}  // namespace lcerl::coordinator
