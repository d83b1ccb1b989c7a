// `lazo dashboard` on a taken port, before it opens the board's.
#include "tests/board/board_command_support.hpp"

// A dashboard that cannot listen (the port is taken) fails before it writes its CSV.
TEST(BoardCommands, ADashboardOnATakenPortWritesNothing) {
  requireBuild();
  const fs::path dir = commandScratch("dashboard_port");
  const int taken = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(taken, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  ASSERT_EQ(::bind(taken, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(taken, 1), 0);
  ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string port = std::to_string(ntohs(address.sin_port));
  const Result r = runLazo("dashboard --sim --listen 127.0.0.1:" + port + " --csv " +
                           quote((dir / "d.csv").string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("lazo: cannot listen on 127.0.0.1:" + port), std::string::npos) << r.err;
  ::close(taken);
  EXPECT_FALSE(fs::exists(dir / "d.csv"));
}
