#include "transport/endpoint.h"

#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace rilo::transport {
namespace {

TEST(EndpointTest, IpcAndTcpWithAPortAreEndpoints) {
  EXPECT_EQ(EndpointProblem("ipc:///tmp/run/sockets/weights"), "");
  EXPECT_EQ(EndpointProblem("tcp://node7:5002"), "");
  EXPECT_EQ(EndpointProblem("tcp://10.0.0.2:65535"), "");
}

TEST(EndpointTest, EachProblemIsNamed) {
  EXPECT_NE(EndpointProblem("ipc://").find("has no path"), std::string::npos);
  EXPECT_NE(EndpointProblem("ipc://" + std::string(108, 'x')).find("the system allows 107"),
            std::string::npos);
  EXPECT_EQ(EndpointProblem("ipc://" + std::string(107, 'x')), "");
  for (const char* bad : {"tcp://host", "tcp://:5000", "tcp://h:0", "tcp://h:65536",
                          "tcp://h:99999999999", "tcp://h:5x"}) {
    EXPECT_NE(EndpointProblem(bad).find("port 1-65535"), std::string::npos) << bad;
  }
  for (const char* bad : {"inproc://w", "udp://h:1", "", "weights"}) {
    EXPECT_NE(EndpointProblem(bad).find("accepted: ipc://PATH or tcp://HOST:PORT"),
              std::string::npos)
        << bad;
  }
}

TEST(EndpointTest, CheckEndpointNamesWhereAndTheValue) {
  try {
    CheckEndpoint("tcp://h", "--to");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--to = \"tcp://h\" needs a host", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(CheckEndpoint("tcp://h:1", "--to"));
}

}  // namespace
}  // namespace rilo::transport
