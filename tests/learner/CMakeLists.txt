# learner/: the elite-transition inbox, SGD mutation with its buffers and state sampling, the side thread.
lcerl_add_test(learner_test SOURCES elite_inbox_test.cc sgd_mutation_test.cc side_thread_test.cc LIBS lcerl_learner_service)
