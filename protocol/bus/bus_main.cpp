// pta-bus: a virtual CAN bus on TCP that speaks the socketcand protocol, for the emulator, controllers and CAN tools.

#include "protocol/bus/bus_server.hpp"

#include "common/program.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <csignal>

int main(int argc, char** argv) {
  CLI::App app{"pta-bus: virtual CAN bus speaking the socketcand protocol (every frame reaches every other client)"};
  pta::program::set_up(app, "pta-bus");
  std::string address = "127.0.0.1";
  std::uint16_t port = pta::protocol::socketcand::default_port;
  std::vector<std::string> channels{"vcan0"};
  std::string port_file;
  pta::protocol::BusLimits limits;
  app.add_option("--bind", address, "address to listen on (default 127.0.0.1: this host only)");
  app.add_option("--port", port, "TCP port; 0 picks a free one")->capture_default_str();
  app.add_option("--channel", channels, "bus names clients may open")->capture_default_str();
  app.add_option("--port-file", port_file, "write the port listened on to this file once listening");
  app.add_option("--max-clients", limits.max_clients, "clients at once; more are refused")
      ->capture_default_str()
      ->check(pta::program::within(1, 100000, "clients"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pta::usage_exit(app, e);
  }
  try {
    boost::asio::io_context io;
    pta::protocol::BusServer server(io, address, port, channels, limits);
    if (!port_file.empty()) pta::protocol::write_port_file(port_file, server.port());
    spdlog::info("listening on {}:{}", address, server.port());
    if (!server.loopback_only())
      spdlog::warn("{} is reachable from other hosts: anyone there can send any frame on this bus, the valve's "
                   "included (docs/wire-protocol.md)",
                   address);
    boost::asio::signal_set signals(io, SIGINT, SIGTERM);
    signals.async_wait([&](const boost::system::error_code&, int) { io.stop(); });
    boost::asio::steady_timer report(io);
    std::string reported;
    std::function<void()> schedule = [&] {
      report.expires_after(std::chrono::seconds(1));
      report.async_wait([&](const boost::system::error_code& error) {
        if (error) return;
        const std::string trouble = pta::protocol::describe_trouble(server.counters());
        if (trouble != reported) spdlog::warn("{}", trouble); // at most a line a second, only when it changed
        reported = trouble;
        schedule();
      });
    };
    schedule();
    io.run();
    const std::string trouble = pta::protocol::describe_trouble(server.counters());
    spdlog::info("frames {}{}{}", server.counters().frames.load(), trouble.empty() ? "" : "; ", trouble);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return pta::exit_bad_input;
  }
  return 0;
}
