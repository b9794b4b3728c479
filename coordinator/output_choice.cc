#include "coordinator/output_choice.h"

namespace lcerl::coordinator {

OutputActor ChooseOutput(double rl_return, bool has_elite, double best_elite_return) {
  return has_elite && best_elite_return > rl_return ? OutputActor::kBestElite : OutputActor::kRlActor;
}

const char* OutputActorName(OutputActor actor) {
  return actor == OutputActor::kBestElite ? "best_elite" : "rl_actor";
}

}  // namespace lcerl::coordinator
