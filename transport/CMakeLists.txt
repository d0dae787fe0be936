# rilo_transport: ZeroMQ sockets with deadlines, caps and single-frame messages; shared by
# every role like common/.
rilo_library(rilo_transport
  SRCS socket.cc
  DEPS cppzmq)

rilo_test(transport_test
  SRCS socket_test.cc
  DEPS rilo_transport)
