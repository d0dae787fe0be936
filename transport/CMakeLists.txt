# rilo_transport: ZeroMQ sockets with deadlines, caps and single-frame messages; shared by
# every role like common/.
rilo_library(rilo_transport
  SRCS curve.cc endpoint.cc envelope.cc socket.cc
  DEPS cppzmq rilo_common rilo_proto)

rilo_test(transport_test
  SRCS curve_test.cc endpoint_test.cc envelope_test.cc socket_test.cc
  DEPS rilo_transport)
