#rilo_replay : recorded trajectory logs streamed into a running discriminator or learner
#(`rilo replay`).Speaks to the roles only through proto / and transport /, as an actor does.
rilo_library(
    rilo_replay SRCS replayer.cc DEPS rilo_transport rilo_trajectory_log rilo_common rilo_proto)

    rilo_test(replayer_test SRCS replayer_test.cc DEPS rilo_replay)
