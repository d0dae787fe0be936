# rilo_common: what every stage and role shares and nothing heavy (no torch, zmq, protobuf;
# spdlog for the role loggers).
rilo_library(rilo_common
  SRCS allocator.cc check.cc checked_file.cc crc32c.cc file_util.cc logging.cc peer_watch.cc png.cc progress.cc
       record_io.cc shard_pool.cc thread_name.cc
  DEPS Threads::Threads ZLIB::ZLIB spdlog::spdlog)

rilo_test(common_test
  SRCS checked_file_test.cc crc32c_test.cc logging_test.cc peer_watch_test.cc progress_test.cc
       record_io_test.cc rng_test.cc
       shard_pool_test.cc thread_name_test.cc
  DEPS rilo_common)
# Changes the process's malloc settings, so it gets a binary of its own.
rilo_test(allocator_test
  SRCS allocator_test.cc
  DEPS rilo_common)
# Replaces operator new to watch allocation sizes, so it gets a binary of its own (and no
# ThreadSanitizer build, whose runtime owns the allocator).
if(NOT RILO_TSAN)
  rilo_test(record_io_alloc_test
    SRCS record_io_alloc_test.cc
    DEPS rilo_common)
endif()
