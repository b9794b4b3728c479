# The learner service's units that need no DDS participant: the elite-transition inbox.
lcerl_add_test(learner_test SOURCES elite_inbox_test.cc LIBS lcerl_learner_service)
