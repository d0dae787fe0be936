# rilo_model: the LibTorch networks shared by actors (inference) and the learner (training).
# Only files that need LibTorch include it; network_config.h does not.
rilo_library(rilo_model
  SRCS compute_threads.cc conv3x3.cc fused_adam.cc network_config.cc policy_network.cc policy_snapshot.cc
       replicas.cc residual_norm_relu.cc state_encoder.cc weights.cc
  DEPS rilo_common rilo_env rilo_env_settings rilo_proto ${TORCH_LIBRARIES})

rilo_test(model_test
  SRCS compute_threads_test.cc conv3x3_test.cc fused_adam_test.cc policy_network_test.cc policy_snapshot_test.cc
       residual_norm_relu_test.cc
       weights_test.cc
  DEPS rilo_model)

# The hand-written kernels: -O3 lets GCC vectorize their selects and conversions (its -O2 cost
# model keeps them scalar, 2-3x slower; model/residual_norm_relu.cc).
set_source_files_properties(residual_norm_relu.cc PROPERTIES COMPILE_OPTIONS "-O3")
# fused_adam.cc: also -fno-math-errno, without which GCC keeps sqrtf scalar (errno on v < 0,
# which Adam's second moment never is).
set_source_files_properties(fused_adam.cc PROPERTIES COMPILE_OPTIONS "-O3;-fno-math-errno")
# conv3x3.cc: -O3 for the unrolled register blocks, and -ffp-contract=fast so that its
# multiply-adds become FMA instructions (ISO C++ mode, -std=c++20, turns contraction off).
set_source_files_properties(conv3x3.cc PROPERTIES COMPILE_OPTIONS "-O3;-ffp-contract=fast")
