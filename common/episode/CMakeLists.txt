# lcerl_episode: running episodes of an action source on an env, and noise-free evaluations: the one loop that the
# learner, the rollout workers and the reference runner share. Built with the project's default flags (not lcerl_env's
# -ffp-contract=off), as when these lived in the role folders, so numbers stay as they were.
lcerl_library(lcerl_episode episode_runner.cc evaluation.cc task_options.cc)
target_link_libraries(lcerl_episode PUBLIC lcerl_env lcerl_nn lcerl_config lcerl_rng lcerl_util)
