# rilo_proto: generated C++ for the wire formats. Only protobuf headers leak from here.
set(RILO_PROTO_FILES ${CMAKE_CURRENT_SOURCE_DIR}/rilo/trajectory.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/rilo/doom_settings.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/rilo/messages.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/rilo/policy.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/rilo/status.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/rilo/train_config.proto
                     ${CMAKE_CURRENT_SOURCE_DIR}/tensorboard/event.proto)
set(RILO_PROTO_OUT ${PROJECT_BINARY_DIR}/proto)
file(MAKE_DIRECTORY ${RILO_PROTO_OUT}/rilo ${RILO_PROTO_OUT}/tensorboard)

set(generated)
foreach(proto ${RILO_PROTO_FILES})
  get_filename_component(stem ${proto} NAME_WE)
  get_filename_component(dir ${proto} DIRECTORY)
  get_filename_component(package ${dir} NAME)
  set(out ${RILO_PROTO_OUT}/${package}/${stem})
  list(APPEND generated ${out}.pb.cc ${out}.pb.h)
  add_custom_command(
    OUTPUT ${out}.pb.cc ${out}.pb.h
    COMMAND protobuf::protoc --cpp_out=${RILO_PROTO_OUT} -I ${CMAKE_CURRENT_SOURCE_DIR} ${proto}
    DEPENDS ${RILO_PROTO_FILES} protobuf::protoc
    COMMENT "protoc ${stem}.proto"
    VERBATIM)
endforeach()

add_library(rilo_proto STATIC ${generated})
# Generated code is not ours: no -Werror, but sanitizers still apply.
target_compile_options(rilo_proto PRIVATE ${RILO_SANITIZER_FLAGS})
target_include_directories(rilo_proto SYSTEM PUBLIC ${RILO_PROTO_OUT})
target_link_libraries(rilo_proto PUBLIC protobuf::libprotobuf)
set_target_properties(rilo_proto PROPERTIES POSITION_INDEPENDENT_CODE ON)
