#pragma once
// `hvi serve [--db FILE] [--host 127.0.0.1] [--port 8080] [--workers N] [--token T] [--max-queue N]
// [--max-queue-per-submitter N] [--allowed-origin URL]... [--max-connections N]` (SPEC §7, §8): the
// HTTP service over the same SQLite file as the command line (docs/http-api.md).
#include <string>
#include <vector>

namespace hvi::cli {

// `args` are the arguments after "serve". Serves until SIGINT or SIGTERM; exit status 0 then, 1
// when it cannot start (file locked by another server, address in use), 2 bad input.
int command_serve(const std::vector<std::string>& args);

extern const char* const serve_help;

}  // namespace hvi::cli
